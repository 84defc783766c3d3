#include <atomic>
#include <chrono>
#include <thread>

#include <gtest/gtest.h>

#include "spatialpin/util/expect_error_test.h"
#include <nlohmann/json.hpp>

#include "spatialpin/models/depth_estimator.h"
#include "spatialpin/models/intrinsics_estimator.h"
#include "spatialpin/models/kserve_client.h"
#include "spatialpin/util/error.h"

// After Eigen: httplib pulls in <resolv.h>, whose `_res` macro breaks Eigen's headers.
#include <httplib.h>

namespace spatialpin {
namespace {

using Clock = std::chrono::steady_clock;

enum class Fault { kNone, k503Once, k429Once, k500Always, kSlow, kMalformed, kWrongShape, kShortData };

// A KServe v2 REST server on loopback serving "depth" (1x3x4x6 input,
// depth = 2 * channel mean + 0.5) and "fov" (always 60 degrees), with an
// injectable fault on the infer endpoint.
class V2Server {
 public:
  explicit V2Server(Fault fault = Fault::kNone) : fault_(fault) {
    svr_.Get("/v2/health/ready", [](const httplib::Request&, httplib::Response& res) { res.set_content("{}", "application/json"); });
    svr_.Get(R"(/v2/models/(depth|fov)/ready)", [](const httplib::Request&, httplib::Response& res) {
      res.set_content("{}", "application/json");
    });
    svr_.Get("/v2/models/depth", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(R"({"name": "depth", "platform": "onnxruntime_onnx",
        "inputs": [{"name": "pixels", "datatype": "FP32", "shape": [1, 3, 4, 6]}],
        "outputs": [{"name": "depth", "datatype": "FP32", "shape": [1, 1, 4, 6]}]})", "application/json");
    });
    svr_.Get("/v2/models/fov", [](const httplib::Request&, httplib::Response& res) {
      res.set_content(R"({"name": "fov", "inputs": [{"name": "pixels", "datatype": "FP32", "shape": [1, 3, 4, 6]}],
        "outputs": [{"name": "fov_deg", "datatype": "FP32", "shape": [1]}]})", "application/json");
    });
    svr_.Post(R"(/v2/models/(depth|fov)/infer)", [this](const httplib::Request& req, httplib::Response& res) {
      Infer(req, res);
    });
    port_ = svr_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { svr_.listen_after_bind(); });
    // httplib's stop() is a no-op before the accept loop runs, so wait for it.
    while (!svr_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~V2Server() {
    svr_.stop();
    thread_.join();
  }
  std::string Url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  int infer_calls() const { return calls_; }
  double seconds_between_first_two_calls() const {
    return std::chrono::duration<double>(second_call_ - first_call_).count();
  }

 private:
  void Infer(const httplib::Request& req, httplib::Response& res) {
    const int call = ++calls_;
    (call == 1 ? first_call_ : second_call_) = Clock::now();
    if ((fault_ == Fault::k503Once && call == 1) || fault_ == Fault::k500Always) {
      res.status = call == 1 && fault_ == Fault::k503Once ? 503 : 500;
      res.set_content(R"({"error": "model is loading"})", "application/json");
      return;
    }
    if (fault_ == Fault::k429Once && call == 1) {
      res.status = 429;
      res.set_header("Retry-After", "1");
      return;
    }
    if (fault_ == Fault::kSlow) std::this_thread::sleep_for(std::chrono::milliseconds(800));
    if (fault_ == Fault::kMalformed) {
      res.set_content(R"({"outputs": [{"name": "depth", )", "application/json");
      return;
    }
    const auto j = nlohmann::json::parse(req.body);
    const auto& in = j["inputs"][0];
    if (in["name"] != "pixels" || in["shape"] != nlohmann::json({1, 3, 4, 6}) || in["datatype"] != "FP32") {
      res.status = 400;
      res.set_content(R"({"error": "unexpected input"})", "application/json");
      return;
    }
    nlohmann::json out;
    if (req.path.find("/fov/") != std::string::npos) {
      out = {{"name", "fov_deg"}, {"datatype", "FP32"}, {"shape", {1}}, {"data", {60.0}}};
    } else {
      const std::vector<float> x = in["data"].get<std::vector<float>>();
      std::vector<float> d(24);
      for (int i = 0; i < 24; ++i) d[i] = 2 * (x[i] + x[24 + i] + x[48 + i]) / 3 + 0.5f;
      int channels = 1;
      if (fault_ == Fault::kWrongShape) {
        channels = 2;
        d.insert(d.end(), d.begin(), d.end());
      }
      if (fault_ == Fault::kShortData) d.resize(5);
      out = {{"name", "depth"}, {"datatype", "FP32"}, {"shape", {1, channels, 4, 6}}, {"data", d}};
    }
    res.set_content(nlohmann::json({{"model_name", "m"}, {"outputs", {out}}}).dump(), "application/json");
  }

  httplib::Server svr_;
  Fault fault_;
  int port_ = 0;
  std::thread thread_;
  std::atomic<int> calls_{0};
  Clock::time_point first_call_, second_call_;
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
    V2Server server(Fault::kShortData);
    const std::string e = ErrorOf([&] { KServeClient(server.Url(), "depth", Fast()).Infer({Input()}); });
    EXPECT_NE(e.find("5 values"), std::string::npos) << e;
  }
  {
    V2Server server(Fault::kWrongShape);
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
