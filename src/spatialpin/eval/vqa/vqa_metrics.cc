#include "spatialpin/eval/vqa/vqa_metrics.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace spatialpin::vqa {

void GroupMetrics::Add(const QuestionScore& s) {
  ++questions;
  if (!s.quantitative) {
    ++qualitative;
    qualitative_correct += s.correct ? 1 : 0;
    return;
  }
  ++quantitative;
  if (!s.ratio) return;
  ++with_number;
  const double r = *s.ratio;
  within_2 += (r >= 0.5 && r <= 2.0);
  within_1_33 += (r >= 0.75 && r <= 1.33);
  within_1_11 += (r >= 0.9 && r <= 1.11);
  band_25 += (r >= 0.75 && r <= 1.25);
  delta_2 += (r > 0 && std::max(r, 1 / r) < 2.0);
  int hits = 0;
  for (int k = 0; k < 10; ++k) hits += std::abs(r - 1) < 1 - (0.5 + 0.05 * k);
  mra_sum += hits / 10.0;
}

double GroupMetrics::QualitativeAccuracy() const {
  return qualitative ? static_cast<double>(qualitative_correct) / qualitative : std::numeric_limits<double>::quiet_NaN();
}

double GroupMetrics::Fraction(int count) const {
  return quantitative ? static_cast<double>(count) / quantitative : std::numeric_limits<double>::quiet_NaN();
}

nlohmann::json GroupMetrics::ToJson() const {
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"questions", questions},
          {"qualitative", qualitative},
          {"qualitative_accuracy", num(QualitativeAccuracy())},
          {"quantitative", quantitative},
          {"output_number_rate", num(Fraction(with_number))},
          {"within_0.5_2", num(Fraction(within_2))},
          {"within_0.75_1.33", num(Fraction(within_1_33))},
          {"within_0.9_1.11", num(Fraction(within_1_11))},
          {"delta_2_success", num(Fraction(delta_2))},
          {"band_0.75_1.25", num(Fraction(band_25))},
          {"mean_relative_accuracy", num(quantitative ? mra_sum / quantitative : std::nan(""))}};
}

VqaSummary Summarise(const std::vector<QuestionScore>& scores) {
  VqaSummary summary;
  for (const auto& s : scores) {
    summary.groups["all"].Add(s);
    summary.groups[s.category].Add(s);
    summary.groups[s.category + "/" + s.family].Add(s);
  }
  return summary;
}

std::string MarkdownTable(const VqaSummary& summary, const std::string& title) {
  auto pct = [](double v) { return std::isfinite(v) ? fmt::format("{:.1f}", 100 * v) : std::string("-"); };
  std::string out = fmt::format("### {}\n\n", title);
  out +=
      "| group | n | qualitative acc. % | output numbers % | in [0.5, 2] % | in [0.75, 1.33] % | in [0.9, 1.11] % "
      "| δ<2 % | ±25 % | MRA % |\n";
  out += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  // "all" first, then the categories, then their families.
  std::vector<std::string> keys;
  for (const auto& [k, g] : summary.groups) keys.push_back(k);
  std::stable_sort(keys.begin(), keys.end(), [](const std::string& a, const std::string& b) {
    auto rank = [](const std::string& k) { return k == "all" ? 0 : (k.find('/') == std::string::npos ? 1 : 2); };
    if (rank(a) != rank(b)) return rank(a) < rank(b);
    return a < b;
  });
  for (const auto& k : keys) {
    const GroupMetrics& g = summary.groups.at(k);
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", k, g.questions,
                       pct(g.QualitativeAccuracy()), pct(g.Fraction(g.with_number)), pct(g.Fraction(g.within_2)),
                       pct(g.Fraction(g.within_1_33)), pct(g.Fraction(g.within_1_11)), pct(g.Fraction(g.delta_2)),
                       pct(g.Fraction(g.band_25)),
                       pct(g.quantitative ? g.mra_sum / g.quantitative : std::nan("")));
  }
  // The paper's own layout (Tables 1-4): metrics as rows, one column per
  // category, in its order.
  std::vector<std::string> categories;
  for (const char* c : {"IaOR", "IaAD", "IrSD"})
    if (summary.groups.contains(c)) categories.push_back(c);
  for (const auto& k : keys)
    if (k != "all" && k.find('/') == std::string::npos &&
        std::find(categories.begin(), categories.end(), k) == categories.end())
      categories.push_back(k);
  const auto paper_table = [&](const std::string& caption,
                               const std::vector<std::pair<std::string, std::function<double(const GroupMetrics&)>>>&
                                   rows) {
    out += fmt::format("\n{}\n\n|  | {} |\n|---|", caption, fmt::join(categories, " | "));
    for (size_t i = 0; i < categories.size(); ++i) out += "---:|";
    out += "\n";
    for (const auto& [name, value] : rows) {
      out += "| " + name + " |";
      for (const auto& c : categories) out += " " + pct(value(summary.groups.at(c))) + " |";
      out += "\n";
    }
  };
  paper_table("Qualitative (the paper's Tables 1 and 3):",
              {{"Accuracy %", [](const GroupMetrics& g) { return g.QualitativeAccuracy(); }}});
  paper_table("Quantitative (the paper's Tables 2 and 4):",
              {{"Output numbers %", [](const GroupMetrics& g) { return g.Fraction(g.with_number); }},
               {"In range [50, 200] %", [](const GroupMetrics& g) { return g.Fraction(g.within_2); }},
               {"In range [75, 133] %", [](const GroupMetrics& g) { return g.Fraction(g.within_1_33); }},
               {"In range [90, 111] %", [](const GroupMetrics& g) { return g.Fraction(g.within_1_11); }}});
  return out;
}

nlohmann::json ToJson(const VqaSummary& summary) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [k, g] : summary.groups) j[k] = g.ToJson();
  return j;
}

}  // namespace spatialpin::vqa
