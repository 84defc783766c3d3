#include "spatialpin/eval/vqa/vqa_metrics.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace spatialpin::vqa {
namespace {

QuestionScore Quant(std::optional<double> ratio, const std::string& family = "distance") {
  return {"q", "IaAD", "quantitative", family, true, false, ratio};
}
QuestionScore Qual(bool correct, const std::string& family = "left_of") {
  return {"q", "IaOR", "qualitative", family, false, correct, std::nullopt};
}

TEST(VqaMetrics, RangesCountMissingNumbersAsMisses) {
  GroupMetrics g;
  for (double r : {1.0, 1.05, 1.2, 1.3, 1.9, 0.4}) g.Add(Quant(r));
  g.Add(Quant(std::nullopt));
  g.Add(Quant(std::nullopt));
  g.Add(Quant(std::numeric_limits<double>::infinity()));  // a true 0 missed: a number, in no band
  EXPECT_EQ(g.quantitative, 9);
  EXPECT_DOUBLE_EQ(g.Fraction(g.with_number), 7.0 / 9);
  EXPECT_EQ(g.within_2, 5);      // all but 0.4
  EXPECT_EQ(g.within_1_33, 4);   // 1.0 1.05 1.2 1.3
  EXPECT_EQ(g.within_1_11, 2);   // 1.0 1.05
  EXPECT_EQ(g.band_25, 3);       // 1.0 1.05 1.2
  EXPECT_EQ(g.delta_2, 5);       // 1/0.4 = 2.5 fails
  // MRA: ratio 1 hits all 10 thresholds, 1.2 (error 0.2 < 1 - t for t <= 0.75) hits 6, 0.4 none.
  GroupMetrics one;
  one.Add(Quant(1.0));
  one.Add(Quant(1.2));
  one.Add(Quant(0.4));
  EXPECT_NEAR(one.mra_sum / one.quantitative, (1.0 + 0.6 + 0.0) / 3, 1e-12);
}

TEST(VqaMetrics, SummaryGroupsAndTable) {
  const std::vector<QuestionScore> scores = {Qual(true), Qual(false), Qual(true, "behind"), Quant(1.0)};
  const VqaSummary s = Summarise(scores);
  EXPECT_EQ(s.groups.at("all").questions, 4);
  EXPECT_DOUBLE_EQ(s.groups.at("IaOR").QualitativeAccuracy(), 2.0 / 3);
  EXPECT_DOUBLE_EQ(s.groups.at("IaOR/left_of").QualitativeAccuracy(), 0.5);
  EXPECT_TRUE(std::isnan(s.groups.at("IaOR").Fraction(0)));
  const std::string table = MarkdownTable(s, "synth");
  EXPECT_NE(table.find("| all | 4 | 66.7 | 100.0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| IaOR/left_of | 2 | 50.0 | - |"), std::string::npos) << table;
  // "all" before categories before families.
  EXPECT_LT(table.find("| all"), table.find("| IaAD |"));
  EXPECT_LT(table.find("| IaOR |"), table.find("| IaAD/distance"));
  // Then the paper's layout: metrics as rows, a column per category.
  EXPECT_NE(table.find("|  | IaOR | IaAD |\n|---|---:|---:|\n| Accuracy % | 66.7 | - |\n"), std::string::npos) << table;
  EXPECT_NE(table.find("| Output numbers % | - | 100.0 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| In range [90, 111] % | - | 100.0 |"), std::string::npos) << table;
  EXPECT_TRUE(ToJson(s)["IaOR"]["output_number_rate"].is_null());
}

}  // namespace
}  // namespace spatialpin::vqa
