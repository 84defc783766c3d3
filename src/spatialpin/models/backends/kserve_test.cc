#include <gtest/gtest.h>

#include "spatialpin/models/registry.h"
#include "spatialpin/util/expect_error_test.h"
#include <nlohmann/json.hpp>

#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/models/backends/kserve_client.h"
#include "spatialpin/util/error.h"

#include "spatialpin/models/backends/kserve_fake_test.h"  // last: httplib

namespace spatialpin {
namespace {

using testing::Fault;
using testing::FakeKServe;
using testing::FakeModel;

enum class Reply { kRight, kTwoChannels, kShortData };

// "depth": 1x3x4x6 input "pixels", depth = 2 * channel mean + 0.5, or a
// misshapen reply; "fov": always 60 degrees.
std::map<std::string, FakeModel> DepthAndFov(Reply reply = Reply::kRight) {
  const auto check = [](const nlohmann::json& in, httplib::Response& res) {
    if (in.is_null() || in["shape"] != nlohmann::json({1, 3, 4, 6}) || in["datatype"] != "FP32") {
      res.status = 400;
      res.set_content(R"({"error": "unexpected input"})", "application/json");
      return false;
    }
    return true;
  };
  FakeModel depth{testing::ImageModelMetadata("depth", 4, 6, "depth"),
                  [=](const nlohmann::json& req, httplib::Response& res) -> nlohmann::json {
                    const auto in = testing::InputNamed(req, "pixels");
                    if (!check(in, res)) return nullptr;
                    const std::vector<float> x = in["data"].get<std::vector<float>>();
                    std::vector<float> d(24);
                    for (int i = 0; i < 24; ++i) d[i] = 2 * (x[i] + x[24 + i] + x[48 + i]) / 3 + 0.5f;
                    int channels = 1;
                    if (reply == Reply::kTwoChannels) {
                      channels = 2;
                      d.insert(d.end(), d.begin(), d.end());
                    }
                    if (reply == Reply::kShortData) d.resize(5);
                    return {{{"name", "depth"}, {"datatype", "FP32"}, {"shape", {1, channels, 4, 6}}, {"data", d}}};
                  }};
  FakeModel fov{testing::ImageModelMetadata("fov", 4, 6, "fov_deg"),
                [=](const nlohmann::json& req, httplib::Response& res) -> nlohmann::json {
                  if (!check(testing::InputNamed(req, "pixels"), res)) return nullptr;
                  return {{{"name", "fov_deg"}, {"datatype", "FP32"}, {"shape", {1}}, {"data", {60.0}}}};
                }};
  return {{"depth", depth}, {"fov", fov}};
}

// The server of the tests below: depth and fov with a fault.
class V2Server : public FakeKServe {
 public:
  explicit V2Server(Fault fault = Fault::kNone, Reply reply = Reply::kRight) : FakeKServe(DepthAndFov(reply), fault) {}
};

KServeOptions Fast() {
  KServeOptions o;
  o.timeout_s = 0.3;
  o.connect_timeout_s = 0.3;
  o.max_attempts = 3;
  o.backoff_s = 0.01;
  o.seed = 7;
  return o;
}

KServeTensor Input() { return {"pixels", {1, 3, 4, 6}, std::vector<float>(72, 0.25f)}; }

using testing::ErrorOf;

TEST(KServeClient, ReadinessMetadataAndInfer) {
  V2Server server;
  const KServeClient client(server.Url(), "depth", Fast());
  client.CheckReady();
  const KServeModelInfo info = client.Metadata();
  EXPECT_EQ(info.input_name, "pixels");
  EXPECT_EQ(info.output_name, "depth");
  EXPECT_EQ(info.input_shape, (std::vector<int64_t>{1, 3, 4, 6}));
  const auto outs = client.Infer({Input()});
  ASSERT_EQ(outs.size(), 1u);
  EXPECT_EQ(outs[0].shape, (std::vector<int64_t>{1, 1, 4, 6}));
  EXPECT_FLOAT_EQ(outs[0].data[7], 2 * 0.25f + 0.5f);
}

TEST(KServeDepth, EndToEndGivesMetricDepthAtImageSize) {
  V2Server server;
  const auto est = MakeDepthEstimator("kserve:" + server.Url() + "#depth");
  const cv::Mat d = est->Estimate(cv::Mat(8, 12, CV_8UC3, cv::Scalar(30, 60, 90)), cv::Mat(), nullptr);
  ASSERT_EQ(d.size(), cv::Size(12, 8));
  EXPECT_NEAR(d.at<float>(7, 11), 2 * (30 + 60 + 90) / 3.0 / 255 + 0.5, 1e-5);
}

TEST(KServeFov, EndToEndGivesFocalLength) {
  V2Server server;
  IntrinsicsInput in;
  in.bgr = cv::Mat(40, 60, CV_8UC3, cv::Scalar::all(1));
  const PinholeCamera cam = MakeIntrinsicsEstimator("kserve:" + server.Url() + "#fov")->Estimate(in);
  EXPECT_NEAR(cam.fy, 40 / (2 * std::tan(M_PI / 6)), 1e-3);
}

TEST(KServeClient, RetriesA503) {
  V2Server server(Fault::k503Once);
  EXPECT_EQ(KServeClient(server.Url(), "depth", Fast()).Infer({Input()}).size(), 1u);
  EXPECT_EQ(server.infer_calls(), 2);
}

TEST(KServeClient, HonoursRetryAfterOn429) {
  V2Server server(Fault::k429Once);
  KServeClient(server.Url(), "depth", Fast()).Infer({Input()});
  EXPECT_EQ(server.infer_calls(), 2);
  // The client's own backoff is 10 ms; the second call waited for Retry-After: 1.
  EXPECT_GE(server.seconds_between_first_two_calls(), 0.95);
}

TEST(KServeClient, GivesUpAfterTheBudgetNamingModelAndStatus) {
  V2Server server(Fault::k500Always);
  const std::string e = ErrorOf([&] { KServeClient(server.Url(), "depth", Fast()).Infer({Input()}); });
  EXPECT_EQ(server.infer_calls(), 3);
  EXPECT_NE(e.find("kserve model depth"), std::string::npos) << e;
  EXPECT_NE(e.find("HTTP 500"), std::string::npos) << e;
  EXPECT_NE(e.find("3 attempts"), std::string::npos) << e;
}

TEST(KServeClient, ClientErrorsAreNotRetried) {
  V2Server server;
  KServeTensor wrong = Input();
  wrong.shape = {1, 3, 6, 4};
  const std::string e = ErrorOf([&] { KServeClient(server.Url(), "depth", Fast()).Infer({wrong}); });
  EXPECT_EQ(server.infer_calls(), 1);
  EXPECT_NE(e.find("HTTP 400"), std::string::npos) << e;
  EXPECT_NE(ErrorOf([&] { KServeClient(server.Url(), "nope", Fast()).Metadata(); }).find("HTTP 404"),
            std::string::npos);
}

TEST(KServeClient, SlowServerTimesOut) {
  V2Server server(Fault::kSlow);
  KServeOptions o = Fast();
  o.max_attempts = 2;
  const std::string e = ErrorOf([&] { KServeClient(server.Url(), "depth", o).Infer({Input()}); });
  EXPECT_NE(e.find("timed out"), std::string::npos) << e;
}

TEST(KServeClient, ServerDownIsAConnectionError) {
  std::string url;
  {
    V2Server gone;
    url = gone.Url();
  }
  const std::string e = ErrorOf([&] { KServeClient(url, "depth", Fast()).CheckReady(); });
  EXPECT_NE(e.find("connection failed"), std::string::npos) << e;
  EXPECT_NE(e.find("/v2/health/ready"), std::string::npos) << e;
  const std::string made = ErrorOf([&] { MakeDepthEstimator("kserve:" + url + "#depth", {"", Fast()}); });
  EXPECT_NE(made.find("kserve model depth"), std::string::npos) << made;
  EXPECT_NE(made.find("3 attempts"), std::string::npos) << made;
}

TEST(KServeClient, MalformedAndMisshapenRepliesAreClearErrors) {
  {
    V2Server server(Fault::kMalformed);
    const std::string e = ErrorOf([&] { KServeClient(server.Url(), "depth", Fast()).Infer({Input()}); });
    EXPECT_NE(e.find("malformed JSON"), std::string::npos) << e;
  }
  {
    V2Server server(Fault::kNone, Reply::kShortData);
    const std::string e = ErrorOf([&] { KServeClient(server.Url(), "depth", Fast()).Infer({Input()}); });
    EXPECT_NE(e.find("5 values"), std::string::npos) << e;
  }
  {
    V2Server server(Fault::kNone, Reply::kTwoChannels);
    const auto est = MakeDepthEstimator("kserve:" + server.Url() + "#depth");
    const std::string e = ErrorOf([&] { est->Estimate(cv::Mat(4, 6, CV_8UC3), cv::Mat(), nullptr); });
    EXPECT_NE(e.find("1x2x4x6"), std::string::npos) << e;
    EXPECT_NE(e.find("kserve model depth"), std::string::npos) << e;
  }
}

TEST(KServeClient, CredentialsNeverReachMessages) {
  EXPECT_EQ(RedactUrl("https://user:s3cret@host:8000/base?token=abc"), "https://host:8000/base");
  const std::string e = ErrorOf([] {
    KServeOptions o = Fast();
    o.max_attempts = 1;
    KServeClient("http://user:s3cret@127.0.0.1:1", "depth", o).CheckReady();
  });
  EXPECT_FALSE(e.empty());
  EXPECT_EQ(e.find("s3cret"), std::string::npos) << e;
}

}  // namespace
}  // namespace spatialpin
