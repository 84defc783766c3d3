#include "spatialpin/models/backends/http_reconstructor.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/util/file_bytes.h"
#include "spatialpin/mesh/mesh_io.h"
#include "spatialpin/mesh/primitives.h"
#include "spatialpin/util/expect_error_test.h"
#include "spatialpin/util/temp_dir_test.h"

#include <httplib.h>  // last: after Eigen and OpenCV

namespace spatialpin {
namespace {

using testing::ErrorOf;

// An image-to-3D service on loopback: checks the RGBA crop it is sent and
// replies with `reply` (status 200), or with `status` alone.
class MeshService {
 public:
  explicit MeshService(std::string reply, int status = 200) : reply_(std::move(reply)), status_(status) {
    svr_.Post("/mesh", [this](const httplib::Request& req, httplib::Response& res) {
      ++calls_;
      content_type_ = req.get_header_value("Content-Type");
      crop_ = cv::imdecode(std::vector<uchar>(req.body.begin(), req.body.end()), cv::IMREAD_UNCHANGED);
      if (status_ != 200) {
        res.status = status_;
        return;
      }
      res.set_content(reply_, "application/octet-stream");
    });
    port_ = svr_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { svr_.listen_after_bind(); });
    while (!svr_.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ~MeshService() {
    svr_.stop();
    thread_.join();
  }
  std::string Url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/mesh"; }
  int calls() const { return calls_; }
  const cv::Mat& crop() const { return crop_; }
  const std::string& content_type() const { return content_type_; }

 private:
  httplib::Server svr_;
  std::string reply_;
  int status_;
  int port_ = 0;
  std::thread thread_;
  std::atomic<int> calls_{0};
  cv::Mat crop_;
  std::string content_type_;
};

HttpRetryOptions Fast() {
  HttpRetryOptions o;
  o.timeout_s = 2;
  o.connect_timeout_s = 0.3;
  o.max_attempts = 2;
  o.backoff_s = 0.01;
  return o;
}

// A 40x30 image with a 10x8 object at (20, 10).
ReconstructionInput Input() {
  ReconstructionInput in;
  in.object_id = 4;
  in.bgr = cv::Mat(30, 40, CV_8UC3, cv::Scalar(5, 6, 7));
  in.mask = cv::Mat::zeros(30, 40, CV_8UC1);
  in.mask(cv::Rect(20, 10, 10, 8)).setTo(255);
  in.bgr(cv::Rect(20, 10, 10, 8)).setTo(cv::Scalar(200, 100, 50));
  return in;
}

class HttpReconstructorTest : public testing::TempDirTest {
 protected:
  std::string MeshBytes(const char* ext) {
    const auto path = dir_ / (std::string("box") + ext);
    if (std::string(ext) == ".ply") WritePly(path, MakeBox(0.2, 0.1, 0.3).mesh, PlyFormat::kAscii);
    else WriteFileAtomic(path, "# a tetrahedron\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
    return ReadFileBytes(path);
  }
};

TEST_F(HttpReconstructorTest, PostsTheRgbaCropAndReadsPlyAndObj) {
  MeshService ply(MeshBytes(".ply"));
  const Reconstruction r = HttpReconstructor(ply.Url(), Fast()).Reconstruct(Input());
  EXPECT_EQ(r.source, "http");
  EXPECT_FALSE(r.posed_in_camera);
  EXPECT_EQ(r.mesh.vertices.size(), MakeBox(0.2, 0.1, 0.3).mesh.vertices.size());
  const auto [lo, hi] = r.mesh.Bounds();
  EXPECT_NEAR(hi.z() - lo.z(), 0.3, 1e-6);
  // The crop: the 10x8 box grown by 10 % (1 px) each side, alpha = mask.
  EXPECT_EQ(ply.content_type(), "image/png");
  ASSERT_EQ(ply.crop().type(), CV_8UC4);
  EXPECT_EQ(ply.crop().size(), cv::Size(12, 10));
  EXPECT_EQ(ply.crop().at<cv::Vec4b>(0, 0), cv::Vec4b(5, 6, 7, 0));
  EXPECT_EQ(ply.crop().at<cv::Vec4b>(5, 5), cv::Vec4b(200, 100, 50, 255));

  MeshService obj(MeshBytes(".obj"));
  EXPECT_EQ(HttpReconstructor(obj.Url(), Fast()).Reconstruct(Input()).mesh.faces.size(), 4u);
}

TEST_F(HttpReconstructorTest, FaultsNameTheServiceAndObject) {
  {
    MeshService garbage("<html>busy</html>");
    const std::string e = ErrorOf([&] { HttpReconstructor(garbage.Url(), Fast()).Reconstruct(Input()); });
    EXPECT_NE(e.find("http reconstructor at " + garbage.Url() + " (object 4)"), std::string::npos) << e;
    EXPECT_NE(e.find("not a GLB, PLY or OBJ"), std::string::npos) << e;
  }
  {
    MeshService corrupt("ply\nformat ascii 1.0\nelement vertex 3\nend_header\n1 2\n");
    const std::string e = ErrorOf([&] { HttpReconstructor(corrupt.Url(), Fast()).Reconstruct(Input()); });
    EXPECT_NE(e.find("not a usable ply mesh"), std::string::npos) << e;
  }
  {
    MeshService failing("", 503);
    const std::string e = ErrorOf([&] { HttpReconstructor(failing.Url(), Fast()).Reconstruct(Input()); });
    EXPECT_EQ(failing.calls(), 2);  // retried once
    EXPECT_NE(e.find("HTTP 503"), std::string::npos) << e;
  }
  std::string url;
  {
    MeshService gone("");
    url = gone.Url();
  }
  const std::string down = ErrorOf([&] { HttpReconstructor(url, Fast()).Reconstruct(Input()); });
  EXPECT_NE(down.find("connection failed"), std::string::npos) << down;
  ReconstructionInput empty = Input();
  empty.mask.setTo(0);
  EXPECT_NE(ErrorOf([&] { HttpReconstructor(url, Fast()).Reconstruct(empty); }).find("mask is empty"),
            std::string::npos);
}

TEST(FileReconstructor, GivenMeshOrFallbackOrError) {
  ReconstructionInput in = Input();
  EXPECT_NE(ErrorOf([&] { FileReconstructor().Reconstruct(in); }).find("object 4 has no mesh file"),
            std::string::npos);
  EXPECT_EQ(MeshExtensionOf("glTF\x02"), ".glb");
  EXPECT_EQ(MeshExtensionOf("\n v 1 2 3"), ".obj");
  EXPECT_EQ(MeshExtensionOf("{\"error\": 1}"), "");
}

}  // namespace
}  // namespace spatialpin
