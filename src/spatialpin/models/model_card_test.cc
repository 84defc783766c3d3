#include "spatialpin/models/model_card.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "spatialpin/models/models_config.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

nlohmann::json Card(nlohmann::json output) {
  return {{"input_width", 4}, {"input_height", 2}, {"output", std::move(output)}};
}

TEST(ModelCard, ParsesDefaultsAndUnits) {
  const ModelCard c = ModelCard::FromJson(Card({{"kind", "metric_depth"}, {"units", "mm"}}), "card");
  EXPECT_EQ(c.input_width, 4);
  EXPECT_EQ(c.input_height, 2);
  EXPECT_TRUE(c.rgb);
  EXPECT_DOUBLE_EQ(c.unit, 0.001);
  const ModelCard fov = ModelCard::FromJson(Card({{"kind", "fov_v"}}), "card");
  EXPECT_FALSE(fov.IsDepth());
  EXPECT_NEAR(fov.unit, M_PI / 180, 1e-15);
}

TEST(ModelCard, RejectsBadFieldsNamingTheCard) {
  const auto fails = [](const nlohmann::json& j, const std::string& needle) {
    try {
      ModelCard::FromJson(j, "card X");
      ADD_FAILURE() << "accepted " << j.dump();
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("card X"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  fails({{"input_height", 2}, {"output", {{"kind", "metric_depth"}}}}, "input_width");
  fails(Card({{"kind", "normals"}}), "output.kind");
  fails(Card({{"kind", "metric_depth"}, {"units", "deg"}}), "output.units");
  fails(Card({{"kind", "fov_v"}, {"units", "m"}}), "output.units");
  nlohmann::json bad_std = Card({{"kind", "metric_depth"}});
  bad_std["std"] = {1, 0, 1};
  fails(bad_std, "std");
  nlohmann::json bad_order = Card({{"kind", "metric_depth"}});
  bad_order["channel_order"] = "rgba";
  fails(bad_order, "channel_order");
  fails(Card({{"kind", "relative_depth"}, {"scale", 0}}), "scale");
}

TEST(ModelCard, BlobIsReorderedScaledAndNormalised) {
  nlohmann::json j = Card({{"kind", "metric_depth"}});
  j["pixel_scale"] = 0.01;
  j["mean"] = {0.5, 1.0, 1.5};
  j["std"] = {2.0, 4.0, 0.5};
  const ModelCard c = ModelCard::FromJson(j, "card");
  const cv::Mat bgr(4, 8, CV_8UC3, cv::Scalar(30, 20, 10));  // b, g, r
  const cv::Mat blob = c.MakeInputBlob(bgr);
  ASSERT_EQ(blob.dims, 4);
  EXPECT_EQ(blob.size[1], 3);
  EXPECT_EQ(blob.size[2], 2);
  EXPECT_EQ(blob.size[3], 4);
  const float* p = blob.ptr<float>();
  const int plane = 2 * 4;
  EXPECT_NEAR(p[0], (0.10 - 0.5) / 2.0, 1e-6);          // r first
  EXPECT_NEAR(p[plane], (0.20 - 1.0) / 4.0, 1e-6);      // then g
  EXPECT_NEAR(p[2 * plane], (0.30 - 1.5) / 0.5, 1e-6);  // then b
}

TEST(ModelCard, OutputKindsBecomeMetresWithInvalidMarked) {
  const cv::Mat raw = (cv::Mat_<float>(1, 4) << 2.0f, 0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN());
  const auto depth = [&](const nlohmann::json& out) {
    return ModelCard::FromJson(Card(out), "card").ToMetricDepth(raw, cv::Size(4, 1));
  };
  const cv::Mat metric = depth({{"kind", "metric_depth"}, {"units", "cm"}});
  EXPECT_FLOAT_EQ(metric.at<float>(0, 0), 0.02f);
  EXPECT_EQ(metric.at<float>(0, 1), 0.f);
  EXPECT_EQ(metric.at<float>(0, 2), 0.f);
  EXPECT_EQ(metric.at<float>(0, 3), 0.f);
  const cv::Mat inverse = depth({{"kind", "inverse_depth"}, {"scale", 0.5}, {"shift", 0.25}});
  EXPECT_FLOAT_EQ(inverse.at<float>(0, 0), 1.f / 1.25f);
  EXPECT_FLOAT_EQ(inverse.at<float>(0, 1), 4.f);  // 1 / 0.25
  EXPECT_EQ(inverse.at<float>(0, 2), 0.f);        // 1 / -0.25 is behind the camera
  const cv::Mat relative = depth({{"kind", "relative_depth"}, {"scale", 3}, {"shift", 1}, {"max_depth_m", 5}});
  EXPECT_EQ(relative.at<float>(0, 0), 0.f);  // 7 m beyond max_depth_m
  EXPECT_FLOAT_EQ(relative.at<float>(0, 1), 1.f);
}

TEST(ModelCard, DepthIsResizedToTheImage) {
  const cv::Mat raw = (cv::Mat_<float>(1, 2) << 1.0f, 0.0f);
  const cv::Mat d = ModelCard::FromJson(Card({{"kind", "metric_depth"}}), "card").ToMetricDepth(raw, cv::Size(6, 3));
  ASSERT_EQ(d.size(), cv::Size(6, 3));
  EXPECT_EQ(d.at<float>(2, 2), 1.f);
  EXPECT_EQ(d.at<float>(0, 3), 0.f);  // invalid stays invalid, not blended
}

TEST(ModelCard, FovOutsideRangeIsAnError) {
  const ModelCard c = ModelCard::FromJson(Card({{"kind", "fov_v"}}), "card");
  EXPECT_NEAR(c.ToFovRadians(90, "m"), M_PI / 2, 1e-12);
  EXPECT_THROW(c.ToFovRadians(180, "m"), Error);
  EXPECT_THROW(c.ToFovRadians(-3, "m"), Error);
}

}  // namespace
}  // namespace spatialpin

namespace spatialpin {
namespace {

ModelCard BoxCard(const char* format, bool normalized) {
  return ModelCard::FromJson({{"input_width", 16}, {"input_height", 12}, {"box_format", format},
                              {"box_normalized", normalized}, {"output", {{"kind", "mask"}}}},
                             "card");
}

TEST(ModelCard, BoxesAreWrittenInTheCardsConventionAndReadBack) {
  const cv::Size image(64, 48);  // 4x the input
  const cv::Rect box(8, 12, 24, 20);
  const auto values = [&](const ModelCard& c) {
    const cv::Mat v = c.BoxToModel(box, image);
    return std::vector<float>(v.ptr<float>(), v.ptr<float>() + 4);
  };
  EXPECT_EQ(values(BoxCard("xyxy", false)), (std::vector<float>{2, 3, 8, 8}));
  EXPECT_EQ(values(BoxCard("xywh", false)), (std::vector<float>{2, 3, 6, 5}));
  const std::vector<float> c = values(BoxCard("cxcywh", true)), expected = {5.f / 16, 5.5f / 12, 6.f / 16, 5.f / 12};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(c[i], expected[i], 1e-6) << i;
  for (const char* f : {"xyxy", "xywh", "cxcywh"})
    for (bool n : {false, true}) {
      const ModelCard c = BoxCard(f, n);
      EXPECT_EQ(c.BoxFromModel(c.BoxToModel(box, image).ptr<float>(), image), box) << f << n;
    }
  EXPECT_THROW(BoxCard("yxyx", false), Error);
}

TEST(ModelCard, MaskInputPolarityAndMaskOutputThreshold) {
  nlohmann::json j = {{"input_width", 2}, {"input_height", 1}, {"mask_hole_value", 0}, {"output", {{"kind", "image"}}}};
  const ModelCard c = ModelCard::FromJson(j, "card");
  EXPECT_DOUBLE_EQ(c.scale, 255);  // an image output undoes the default pixel scale
  cv::Mat hole = cv::Mat::zeros(2, 4, CV_8UC1);
  hole.colRange(0, 2).setTo(255);
  const cv::Mat blob = c.MakeMaskBlob(hole);
  ASSERT_EQ(blob.total(), 2u);
  EXPECT_EQ(blob.ptr<float>()[0], 0.f);  // hole fed as 0
  EXPECT_EQ(blob.ptr<float>()[1], 1.f);
  j["mask_hole_value"] = 0.5;
  EXPECT_THROW(ModelCard::FromJson(j, "card"), Error);

  const ModelCard logits = ModelCard::FromJson(
      {{"input_width", 2}, {"input_height", 1}, {"output", {{"kind", "mask"}, {"threshold", 0.8}}}}, "card");
  const ModelCard probs = ModelCard::FromJson(
      {{"input_width", 2}, {"input_height", 1}, {"output", {{"kind", "mask"}, {"activation", "probability"}}}}, "card");
  const cv::Mat raw = (cv::Mat_<float>(1, 3) << 1.0f, 1.5f, 0.6f);  // sigmoid: 0.73, 0.82, 0.65
  const cv::Mat a = logits.ToMask(raw, {3, 1}), b = probs.ToMask(raw, {3, 1});
  EXPECT_EQ(std::vector<uchar>(a.begin<uchar>(), a.end<uchar>()), (std::vector<uchar>{0, 255, 0}));
  EXPECT_EQ(std::vector<uchar>(b.begin<uchar>(), b.end<uchar>()), (std::vector<uchar>{255, 255, 255}));
}

}  // namespace
}  // namespace spatialpin

namespace spatialpin {
namespace {

// The README's example cards and config stay loadable.
TEST(ModelCard, ExampleCardsAndConfigParse) {
  const auto dir = std::filesystem::path(SPATIALPIN_SOURCE_DIR) / "examples/model_cards";
  int cards = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().filename() == "models.json") continue;
    const ModelCard card = ModelCard::Load(entry.path());
    EXPECT_TRUE(card.model_path.empty() || std::filesystem::path(card.model_path).is_absolute()) << entry.path();
    ++cards;
  }
  EXPECT_EQ(cards, 5);
  const ModelsConfig config = ModelsConfig::Load(dir / "models.json");
  EXPECT_EQ(config.segmenter.spec, "onnx:" + (dir / "sam_box.json").string());
  EXPECT_EQ(config.reconstructor.options.kserve.max_attempts, 2);
}

ModelCard Sized(int w, int h, nlohmann::json extra) {
  nlohmann::json j = {{"input_width", w}, {"input_height", h}, {"output", {{"kind", "mask"}}}};
  j.update(extra);
  return ModelCard::FromJson(j, "card");
}

TEST(ModelCardLayout, SamLongSidePadKeepsTheAspectAndPadsRightAndBottom) {
  const ModelCard c = Sized(1024, 1024, {{"resize", "long_side_pad"}});
  const InputLayout l = c.LayoutFor(cv::Size(640, 480));
  EXPECT_EQ(l.content, cv::Size(1024, 768));
  EXPECT_EQ(l.canvas, cv::Size(1024, 1024));
  EXPECT_EQ(l.offset, cv::Point(0, 0));
  // A 256x256 mask over the canvas: the top 192 rows are the image.
  EXPECT_EQ(l.ContentIn(cv::Size(256, 256)), cv::Rect(0, 0, 256, 192));
  // Boxes go through the same scale, and back.
  const cv::Mat v = c.BoxToModel(cv::Rect(100, 50, 200, 100), cv::Size(640, 480));
  EXPECT_FLOAT_EQ(v.ptr<float>()[0], 160);
  EXPECT_FLOAT_EQ(v.ptr<float>()[3], 240);
  EXPECT_EQ(c.BoxFromModel(v.ptr<float>(), cv::Size(640, 480)), cv::Rect(100, 50, 200, 100));
  const cv::Mat blob = c.MakeInputBlob(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(255)));
  EXPECT_EQ(blob.size[2], 1024);
  EXPECT_FLOAT_EQ(blob.ptr<float>()[1023 * 1024], 0);  // padding: zero after normalisation
  EXPECT_FLOAT_EQ(blob.ptr<float>()[0], 1);
}

TEST(ModelCardLayout, LetterboxCentresAndMultiplesRoundUp) {
  const ModelCard c = Sized(100, 100, {{"resize", "letterbox"}, {"multiple_of", 8}});
  const InputLayout l = c.LayoutFor(cv::Size(200, 100));
  EXPECT_EQ(l.canvas, cv::Size(104, 104));
  EXPECT_EQ(l.content, cv::Size(100, 50));
  EXPECT_EQ(l.offset, cv::Point(2, 27));
  const cv::Mat v = ModelCard::FromJson({{"input_width", 100}, {"input_height", 100}, {"resize", "letterbox"},
                                         {"box_format", "cxcywh"}, {"box_normalized", true},
                                         {"output", {{"kind", "boxes"}}}},
                                        "card")
                        .BoxToModel(cv::Rect(0, 0, 200, 100), cv::Size(200, 100));
  EXPECT_FLOAT_EQ(v.ptr<float>()[1], 0.5f);
  EXPECT_FLOAT_EQ(v.ptr<float>()[3], 0.5f);
}

TEST(ModelCardLayout, KeepAspectReachesTheInputSizeInMultiplesOf14) {
  const ModelCard c = Sized(518, 518, {{"resize", "keep_aspect"}, {"multiple_of", 14}});
  const InputLayout l = c.LayoutFor(cv::Size(640, 480));
  EXPECT_EQ(l.canvas, cv::Size(700, 518));  // 690.7 rounded up to a multiple of 14
  EXPECT_EQ(l.ContentIn(cv::Size(700, 518)), cv::Rect(0, 0, 700, 518));
}

TEST(ModelCardLayout, NativeKeepsSmallImagesAndShrinksLargeOnes) {
  const ModelCard c = Sized(512, 512, {{"resize", "native"}, {"multiple_of", 8}, {"pad", "reflect"}});
  EXPECT_EQ(c.LayoutFor(cv::Size(301, 205)).canvas, cv::Size(304, 208));
  EXPECT_EQ(c.LayoutFor(cv::Size(301, 205)).content, cv::Size(301, 205));
  EXPECT_EQ(c.LayoutFor(cv::Size(1024, 600)).content, cv::Size(512, 300));
  // Reflect padding mirrors pixels; the mask's padding is never a hole.
  cv::Mat bgr(5, 6, CV_8UC3, cv::Scalar::all(0));
  bgr.at<cv::Vec3b>(3, 4) = cv::Vec3b(255, 255, 255);
  const cv::Mat blob = c.MakeInputBlob(bgr);  // 8x8: row 5 mirrors row 3, column 6 column 4
  EXPECT_FLOAT_EQ(blob.ptr<float>()[3 * 8 + 4], 1);
  EXPECT_FLOAT_EQ(blob.ptr<float>()[5 * 8 + 4], 1);
  EXPECT_FLOAT_EQ(blob.ptr<float>()[3 * 8 + 6], 1);
  EXPECT_FLOAT_EQ(blob.ptr<float>()[4 * 8 + 4], 0);
  const cv::Mat hole = c.MakeMaskBlob(cv::Mat(5, 6, CV_8U, cv::Scalar(255)));
  EXPECT_FLOAT_EQ(hole.ptr<float>()[0], 1);
  EXPECT_FLOAT_EQ(hole.ptr<float>()[7 * 8 + 7], 0);
}

TEST(ModelCardLayout, RealExportFieldsParseAndBadOnesNameTheField) {
  const ModelCard c = ModelCard::FromJson(
      {{"input_width", 1024}, {"input_height", 1024}, {"inputs", {"batched_images", "batched_points", "batched_point_labels"}},
       {"box_format", "corners"}, {"box_shape", {1, 1, 2, 2}}, {"box_labels_name", "batched_point_labels"},
       {"outputs", {"masks", "iou"}}, {"output", {{"kind", "mask"}, {"select_by", "iou"}}}},
      "card");
  EXPECT_EQ(c.inputs.size(), 3u);
  EXPECT_EQ(c.BoxToModel(cv::Rect(0, 0, 10, 10), cv::Size(1024, 1024)).dims, 4);
  const auto fails = [](nlohmann::json extra, const std::string& needle) {
    try {
      Sized(8, 8, extra);
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << "no error for " << extra.dump();
  };
  fails({{"resize", "crop"}}, "card: \"resize\" must be");
  fails({{"multiple_of", 0}}, "\"multiple_of\"");
  fails({{"inputs", {"a", 3}}}, "\"inputs\" must be a non-empty array of names");
  fails({{"box_shape", {3}}}, "\"box_shape\"");
  fails({{"decoder", {{"inputs", {"x"}}}}}, "\"decoder\": \"model\" must name");
  fails({{"tokenizer", {{"vocab", "v.json"}}}}, "\"tokenizer\": \"vocab\" and \"merges\"");
  fails({{"pad", "edge"}}, "\"pad\"");
}

TEST(ModelCardLayout, EfficientSamExampleCardFeedsItsPublishedInterface) {
  const ModelCard c = ModelCard::Load(std::filesystem::path(SPATIALPIN_SOURCE_DIR) / "examples/torchscript/efficient_sam_vitt.json");
  EXPECT_EQ(c.inputs, (std::vector<std::string>{"image", "batched_points", "batched_point_labels"}));
  const cv::Mat points = c.BoxToModel(cv::Rect(10, 20, 30, 40), cv::Size(640, 480));  // fed at its own size
  ASSERT_EQ(points.dims, 4);
  EXPECT_EQ(points.size[3], 2);
  EXPECT_FLOAT_EQ(points.ptr<float>()[2], 40);
  EXPECT_FLOAT_EQ(points.ptr<float>()[3], 60);
  EXPECT_EQ(c.select_by, "iou");
  EXPECT_NE(c.model_path.find("examples/torchscript/efficient_sam_vitt_torchscript.pt"), std::string::npos);
}

}  // namespace
}  // namespace spatialpin
