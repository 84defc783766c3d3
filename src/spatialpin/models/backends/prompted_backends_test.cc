// Box-prompted segmenters, inpainters and the text detector over ONNX and
// KServe v2, on the tiny generated models (scripts/make_test_models.py) and
// loopback servers computing the same functions.

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/models/registry.h"
#include "spatialpin/models/box_detector.h"
#include "spatialpin/models/backends/fronto_test_scene.h"
#include "spatialpin/models/inpainter.h"
#include "spatialpin/models/segmenter.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

#include "spatialpin/models/backends/kserve_fake_test.h"  // last: httplib

namespace spatialpin {
namespace {

using testing::ErrorOf;
using testing::FakeKServe;
using testing::FakeModel;
using testing::MaskIoU;

const std::filesystem::path kData = std::filesystem::path(SPATIALPIN_SOURCE_DIR) / "src/spatialpin/models/testdata";

cv::Mat BoxMask(cv::Size size, const cv::Rect& box) {
  cv::Mat m = cv::Mat::zeros(size, CV_8UC1);
  m(box).setTo(255);
  return m;
}

KServeOptions Fast() {
  KServeOptions o;
  o.timeout_s = 0.5;
  o.connect_timeout_s = 0.3;
  o.max_attempts = 2;
  o.backoff_s = 0.01;
  return o;
}

// --- ONNX box segmenter: box_mask.onnx's mask is its box (normalised xyxy).

TEST(OnnxSegmenter, MaskIsThePromptBoxAtImageSize) {
  const auto seg = MakeSegmenter("onnx:" + (kData / "box_mask.json").string());  // the card names the model
  const cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));  // 4x the model's 16x12 input
  SegmentPrompt p;
  p.box = cv::Rect(8, 12, 24, 20);
  const cv::Mat mask = seg->Segment(bgr, p);
  ASSERT_EQ(mask.size(), bgr.size());
  ASSERT_EQ(mask.type(), CV_8UC1);
  EXPECT_GE(MaskIoU(mask, BoxMask(bgr.size(), *p.box)), 0.9);
  EXPECT_EQ(mask.at<uchar>(22, 20), 255);
  EXPECT_EQ(mask.at<uchar>(40, 50), 0);
}

// Tests that write their own cards.
class Cards : public testing::TempDirTest {};

TEST_F(Cards, SegmenterBoxFormatIsWhatTheModelReads) {
  // Written as xywh to a model reading xyxy: the model sees x1 = w, y1 = h.
  const auto& dir = dir_;
  std::ofstream(dir / "xywh.json") << R"({"input_width": 16, "input_height": 12, "input_name": "image",
    "box_format": "xywh", "box_normalized": true, "model": ")" + (kData / "box_mask.onnx").string() +
                                        R"(", "output": {"kind": "mask"}})";
  const auto seg = MakeSegmenter("onnx:" + (dir / "xywh.json").string());
  SegmentPrompt p;
  p.box = cv::Rect(16, 12, 32, 24);  // xywh: x1 = 32, y1 = 24 as the model reads it
  const cv::Mat mask = seg->Segment(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(0)), p);
  EXPECT_GE(MaskIoU(mask, BoxMask({64, 48}, cv::Rect(16, 12, 16, 12))), 0.85);
}

TEST_F(Cards, SegmenterFaultsNameTheModel) {
  const std::string spec = "onnx:" + (kData / "box_mask.onnx").string();
  const cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar::all(0));
  // Without a box.
  const std::string no_box = ErrorOf([&] { MakeSegmenter(spec, {(kData / "box_mask.json").string(), {}})->Segment(bgr, {}); });
  EXPECT_NE(no_box.find("box_mask.onnx"), std::string::npos) << no_box;
  EXPECT_NE(no_box.find("no box prompt"), std::string::npos) << no_box;
  // A depth card for a segmenter.
  const std::string kind = ErrorOf([&] { MakeSegmenter(spec, {(kData / "affine_depth.json").string(), {}}); });
  EXPECT_NE(kind.find("not mask"), std::string::npos) << kind;
  // A card whose input size is not the model's.
  const auto& dir = dir_;
  std::ofstream(dir / "big.json") << R"({"input_width": 32, "input_height": 24, "input_name": "image",
                                         "box_normalized": true, "output": {"kind": "mask"}})";
  SegmentPrompt p;
  p.box = cv::Rect(1, 1, 5, 5);
  const auto wrong = MakeSegmenter(spec, {(dir / "big.json").string(), {}});
  const std::string size = ErrorOf([&] { wrong->Segment(bgr, p); });
  EXPECT_NE(size.find("box_mask.onnx"), std::string::npos) << size;
  EXPECT_NE(size.find("input size"), std::string::npos) << size;
  // A card naming no model, and a missing model.
  std::ofstream(dir / "nomodel.json") << R"({"input_width": 16, "input_height": 12, "output": {"kind": "mask"}})";
  EXPECT_NE(ErrorOf([&] { MakeSegmenter("onnx:" + (dir / "nomodel.json").string()); }).find("names no \"model\""),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MakeSegmenter("onnx:" + (dir / "gone.onnx").string()); }).find("no model card"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { MakeSegmenter("sam"); }).find("--segmenter \"sam\""), std::string::npos);
}

// --- ONNX inpainter: fill_inpaint.onnx paints the hole rgb (0.2, 0.4, 0.6).

TEST(OnnxInpainter, FillsTheHoleAndLeavesEveryOtherPixel) {
  const auto inp = MakeInpainter("onnx:" + (kData / "fill_inpaint.onnx").string());
  cv::Mat bgr(24, 32, CV_8UC3);
  cv::randu(bgr, 0, 255);
  const cv::Mat hole = BoxMask(bgr.size(), cv::Rect(8, 6, 12, 10));
  const cv::Mat out = inp->Inpaint(bgr, hole);
  ASSERT_EQ(out.size(), bgr.size());
  cv::Mat diff;
  cv::absdiff(out, bgr, diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  EXPECT_EQ(cv::countNonZero(diff & ~hole), 0);  // composited: outside untouched, exactly
  // Away from the hole's edge (where resizing blends in the kept image), the fill.
  for (const cv::Point p : {cv::Point(11, 9), cv::Point(16, 12)})
    EXPECT_EQ(out.at<cv::Vec3b>(p), cv::Vec3b(153, 102, 51)) << p;
  EXPECT_EQ(cv::norm(inp->Inpaint(bgr, cv::Mat::zeros(bgr.size(), CV_8UC1)), bgr, cv::NORM_INF), 0);
}

TEST_F(Cards, InpainterMaskPolarity) {
  // Fed with the hole as 0, the model keeps the hole and paints the rest;
  // the composite then shows the (uniform) original inside the hole.
  const auto& dir = dir_;
  std::ofstream(dir / "zero.json") << R"({"input_width": 16, "input_height": 12, "input_name": "image",
    "mask_hole_value": 0, "model": ")" + (kData / "fill_inpaint.onnx").string() + R"(", "output": {"kind": "image"}})";
  const cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar(7, 77, 177));
  const cv::Mat hole = BoxMask(bgr.size(), cv::Rect(8, 6, 12, 10));
  const cv::Mat out = MakeInpainter("onnx:" + (dir / "zero.json").string())->Inpaint(bgr, hole);
  EXPECT_EQ(out.at<cv::Vec3b>(11, 14), cv::Vec3b(7, 77, 177));
}

// --- KServe: the same functions behind the v2 protocol.

// "boxmask": inputs pixels 1x3x12x16 and box (xyxy, model pixels); logits
// positive inside the box. "fill": inputs pixels and mask; paints the hole.
// "owl": inputs pixels and text (BYTES); a box for "red mug".
std::map<std::string, FakeModel> Models() {
  FakeModel boxmask{testing::ImageModelMetadata("boxmask", 12, 16, "mask"),
                    [](const nlohmann::json& req, httplib::Response& res) -> nlohmann::json {
                      const auto box = testing::InputNamed(req, "box");
                      if (box.is_null() || box["shape"] != nlohmann::json({1, 4})) {
                        res.status = 400;
                        return nullptr;
                      }
                      const auto b = box["data"].get<std::vector<float>>();
                      std::vector<float> logits;
                      for (int v = 0; v < 12; ++v)
                        for (int u = 0; u < 16; ++u)
                          logits.push_back(std::min({u + 0.5f - b[0], b[2] - u - 0.5f, v + 0.5f - b[1], b[3] - v - 0.5f}));
                      return {{{"name", "mask"}, {"datatype", "FP32"}, {"shape", {1, 1, 12, 16}}, {"data", logits}}};
                    }};
  FakeModel fill{testing::ImageModelMetadata("fill", 12, 16, "image"),
                 [](const nlohmann::json& req, httplib::Response& res) -> nlohmann::json {
                   const auto mask = testing::InputNamed(req, "mask");
                   if (mask.is_null()) {
                     res.status = 400;
                     return nullptr;
                   }
                   auto x = testing::InputNamed(req, "pixels")["data"].get<std::vector<float>>();
                   const auto m = mask["data"].get<std::vector<float>>();
                   for (int c = 0; c < 3; ++c)
                     for (int i = 0; i < 192; ++i)
                       if (m[i] > 0.5f) x[c * 192 + i] = 0.2f * (c + 1);
                   return {{{"name", "image"}, {"datatype", "FP32"}, {"shape", {1, 3, 12, 16}}, {"data", x}}};
                 }};
  FakeModel owl{testing::ImageModelMetadata("owl", 12, 16, "boxes"),
                [](const nlohmann::json& req, httplib::Response& res) -> nlohmann::json {
                  const auto text = testing::InputNamed(req, "text");
                  if (text.is_null() || text["datatype"] != "BYTES") {
                    res.status = 400;
                    return nullptr;
                  }
                  nlohmann::json boxes = nlohmann::json::array(), scores = nlohmann::json::array();
                  if (text["data"][0] == "red mug") {
                    boxes = {{0, 0, 2, 2}, {4, 3, 10, 9}};  // a weak distractor, then the mug
                    scores = {0.1, 0.9};
                  }
                  return {{{"name", "boxes"}, {"datatype", "FP32"}, {"shape", {scores.size(), 4}}, {"data", boxes}},
                          {{"name", "scores"}, {"datatype", "FP32"}, {"shape", {scores.size()}}, {"data", scores}}};
                }};
  return {{"boxmask", boxmask}, {"fill", fill}, {"owl", owl}};
}

TEST(KServeSegmenter, MaskIsThePromptBox) {
  FakeKServe server(Models());
  const auto seg = MakeSegmenter("kserve:" + server.Url() + "#boxmask", {"", Fast()});
  SegmentPrompt p;
  p.box = cv::Rect(8, 12, 24, 20);
  EXPECT_GE(MaskIoU(seg->Segment(cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(3)), p), BoxMask({64, 48}, *p.box)), 0.9);
}

TEST(KServeInpainter, FillsTheHoleOnly) {
  FakeKServe server(Models());
  const auto inp = MakeInpainter("kserve:" + server.Url() + "#fill", {"", Fast()});
  const cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar(1, 2, 3));
  const cv::Mat out = inp->Inpaint(bgr, BoxMask(bgr.size(), cv::Rect(8, 6, 12, 10)));
  EXPECT_EQ(out.at<cv::Vec3b>(11, 14), cv::Vec3b(153, 102, 51));  // rgb (0.2, 0.4, 0.6) * 255
  EXPECT_EQ(out.at<cv::Vec3b>(5, 8), cv::Vec3b(1, 2, 3));
  EXPECT_EQ(server.infer_calls(), 1);
  inp->Inpaint(bgr, cv::Mat::zeros(bgr.size(), CV_8UC1));
  EXPECT_EQ(server.infer_calls(), 1);  // nothing to fill, no call
}

TEST(KServeDetector, TextPromptsBecomeTheBestBoxForTheSegmenter) {
  FakeKServe server(Models());
  const auto detector = MakeBoxDetector("kserve:" + server.Url() + "#owl", {"", Fast()});
  const cv::Mat bgr(48, 64, CV_8UC3, cv::Scalar::all(0));
  const auto found = detector->Detect(bgr, "red mug");
  ASSERT_EQ(found.size(), 1u);  // the 0.1 distractor is under the default min_score 0.3
  EXPECT_EQ(found[0].box, cv::Rect(16, 12, 24, 24));  // model pixels x4
  EXPECT_TRUE(detector->Detect(bgr, "blue bowl").empty());

  TextPromptedSegmenter seg(MakeBoxDetector("kserve:" + server.Url() + "#owl", {"", Fast()}),
                            MakeSegmenter("onnx:" + (kData / "box_mask.json").string()));
  SegmentPrompt p;
  p.object_id = 3;
  p.description = "red mug";
  p.box = cv::Rect(0, 0, 5, 5);  // replaced by the detection
  EXPECT_GE(MaskIoU(seg.Segment(bgr, p), BoxMask(bgr.size(), found[0].box)), 0.9);
  p.description = "blue bowl";
  const std::string e = ErrorOf([&] { seg.Segment(bgr, p); });
  EXPECT_NE(e.find("kserve model owl"), std::string::npos) << e;
  EXPECT_NE(e.find("\"blue bowl\" (object 3)"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([&] { MakeBoxDetector("onnx:x.onnx"); }).find("--detector"), std::string::npos);
}

TEST(KServeBackends, ServerFaultsNameBackendAndModel) {
  std::string url;
  {
    FakeKServe gone(Models());
    url = gone.Url();
  }
  for (const auto& make : std::vector<std::function<void()>>{
           [&] { MakeSegmenter("kserve:" + url + "#boxmask", {"", Fast()}); },
           [&] { MakeInpainter("kserve:" + url + "#fill", {"", Fast()}); },
           [&] { MakeBoxDetector("kserve:" + url + "#owl", {"", Fast()}); }}) {
    const std::string e = ErrorOf(make);
    EXPECT_NE(e.find("kserve model"), std::string::npos) << e;
    EXPECT_NE(e.find("connection failed"), std::string::npos) << e;
  }
  const cv::Mat bgr(24, 32, CV_8UC3, cv::Scalar::all(0));
  {
    FakeKServe server(Models(), testing::Fault::k500Always);
    const std::string e = ErrorOf([&] { MakeInpainter("kserve:" + server.Url() + "#fill", {"", Fast()})->Inpaint(bgr, BoxMask(bgr.size(), {1, 1, 4, 4})); });
    EXPECT_NE(e.find("kserve model fill"), std::string::npos) << e;
    EXPECT_NE(e.find("HTTP 500"), std::string::npos) << e;
  }
  {
    FakeKServe server(Models(), testing::Fault::kMalformed);
    const std::string e = ErrorOf([&] { MakeBoxDetector("kserve:" + server.Url() + "#owl", {"", Fast()})->Detect(bgr, "red mug"); });
    EXPECT_NE(e.find("kserve model owl"), std::string::npos) << e;
    EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
  }
  {
    FakeKServe server(Models(), testing::Fault::kSlow);
    const std::string e = ErrorOf([&] {
      SegmentPrompt p;
      p.box = cv::Rect(1, 1, 4, 4);
      MakeSegmenter("kserve:" + server.Url() + "#boxmask", {"", Fast()})->Segment(bgr, p);
    });
    EXPECT_NE(e.find("timed out"), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace spatialpin
