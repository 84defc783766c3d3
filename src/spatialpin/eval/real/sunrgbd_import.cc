#include "spatialpin/eval/real/sunrgbd_import.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/image/image_io.h"
#include "spatialpin/util/error.h"

namespace spatialpin::real {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> ReadLines(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot be read", path.string()));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) lines.push_back(line);
  return lines;
}

// The whitespace-separated numbers of one line, with the words before them in `words`.
std::vector<double> Numbers(const std::string& line, const fs::path& path, std::size_t line_no, int words = 0,
                            std::vector<std::string>* out_words = nullptr) {
  std::istringstream in(line);
  std::vector<double> v;
  std::string token;
  for (int i = 0; in >> token; ++i) {
    if (i < words) {
      if (out_words) out_words->push_back(token);
      continue;
    }
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(x))
      throw Error(fmt::format("{}: line {}: '{}' is not a number", path.string(), line_no + 1, token));
    v.push_back(x);
  }
  return v;
}

Eigen::Matrix3d ColumnMajor(const std::vector<double>& v, const fs::path& path, std::size_t line_no, const char* what) {
  if (v.size() != 9)
    throw Error(fmt::format("{}: line {} ({}): expected 9 numbers (a 3x3 matrix, column-major), found {}", path.string(),
                            line_no + 1, what, v.size()));
  Eigen::Matrix3d m;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m(r, c) = v[3 * c + r];
  return m;
}

}  // namespace

PinholeCamera SunrgbdCalib::Camera(int width, int height) const {
  Eigen::Matrix3d k = k_1based;
  k(0, 2) -= 1.0;  // MATLAB's first pixel centre is 1, ours is 0
  k(1, 2) -= 1.0;
  return PinholeCamera::FromK(k, width, height);
}

Eigen::Matrix3d SunrgbdCalib::CameraFromUpright() const {
  // Depth frame (x right, y forward, z up) to OpenCV (x right, y down, z forward).
  Eigen::Matrix3d camera_from_depth;
  camera_from_depth << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return camera_from_depth * upright_from_depth.transpose();
}

SunrgbdCalib ReadSunrgbdCalib(const fs::path& path) {
  const std::vector<std::string> lines = ReadLines(path);
  if (lines.size() < 2) throw Error(fmt::format("{}: expected two lines (Rtilt, K), found {}", path.string(), lines.size()));
  SunrgbdCalib c;
  c.upright_from_depth = ColumnMajor(Numbers(lines[0], path, 0), path, 0, "Rtilt");
  c.k_1based = ColumnMajor(Numbers(lines[1], path, 1), path, 1, "K");
  const Eigen::Matrix3d& r = c.upright_from_depth;
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 || r.determinant() < 0)
    throw Error(fmt::format("{}: line 1 (Rtilt) is not a rotation", path.string()));
  return c;
}

Eigen::Matrix3d SunrgbdBox::UprightFromBox() const {
  return Eigen::AngleAxisd(-heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

std::vector<SunrgbdBox> ReadSunrgbdLabels(const fs::path& path) {
  const std::vector<std::string> lines = ReadLines(path);
  std::vector<SunrgbdBox> boxes;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::vector<std::string> words;
    const std::vector<double> v = Numbers(lines[i], path, i, 1, &words);
    if (v.size() != 12)
      throw Error(fmt::format("{}: line {}: expected a class and 12 numbers (x y w h cx cy cz w l h o1 o2), found {}",
                              path.string(), i + 1, v.size()));
    SunrgbdBox b;
    b.label = words.at(0);
    b.center_upright = {v[4], v[5], v[6]};
    b.half_size = {v[8], v[7], v[9]};  // l along the heading, w across, h up
    if ((b.half_size.array() <= 0).any())
      throw Error(fmt::format("{}: line {}: box sizes must be positive", path.string(), i + 1));
    b.heading_rad = -std::atan2(v[11], v[10]);
    boxes.push_back(b);
  }
  return boxes;
}

GtBox CameraBox(const SunrgbdBox& box, const SunrgbdCalib& calib, int id) {
  const Eigen::Matrix3d camera_from_upright = calib.CameraFromUpright();
  GtBox g;
  g.id = id;
  g.name = box.label;
  g.camera_from_box = Rigid3(Eigen::Matrix3d(camera_from_upright * box.UprightFromBox()),
                             camera_from_upright * box.center_upright);
  g.size_m = 2.0 * box.half_size;
  g.confidence = "exact";
  g.note = "SUN RGB-D annotated amodal box (upright, turned about gravity)";
  return g;
}

std::vector<cv::Mat> OracleMasks(const std::vector<SunrgbdBox>& boxes, const SunrgbdCalib& calib,
                                 const PinholeCamera& camera, const cv::Mat& depth_m, double grow_m,
                                 double bottom_trim_m) {
  const Eigen::Matrix3d upright_from_camera = calib.CameraFromUpright().transpose();
  std::vector<cv::Mat> masks(boxes.size());
  for (cv::Mat& m : masks) m = cv::Mat::zeros(depth_m.size(), CV_8U);
  for (int v = 0; v < depth_m.rows; ++v)
    for (int u = 0; u < depth_m.cols; ++u) {
      const float z = depth_m.at<float>(v, u);
      if (!(z > 0)) continue;
      const Eigen::Vector3d p = upright_from_camera * camera.BackProject({u, v}, z);
      int best = -1;
      double best_volume = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < boxes.size(); ++k) {
        const SunrgbdBox& b = boxes[k];
        const Eigen::Vector3d q = b.UprightFromBox().transpose() * (p - b.center_upright);
        const Eigen::Vector3d& h = b.half_size;
        const bool inside = std::abs(q.x()) <= h.x() + grow_m && std::abs(q.y()) <= h.y() + grow_m &&
                            q.z() <= h.z() + grow_m && q.z() >= -h.z() + bottom_trim_m;
        if (inside && h.prod() < best_volume) {
          best = static_cast<int>(k);
          best_volume = h.prod();
        }
      }
      if (best >= 0) masks[best].at<uchar>(v, u) = 255;
    }
  // Depth holes and speckle make the raw masks ragged, and a ragged contour
  // misleads the contour-based scale calibration: close the holes, drop the specks.
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, {7, 7});
  for (cv::Mat& m : masks) {
    cv::morphologyEx(m, m, cv::MORPH_CLOSE, kernel);
    cv::morphologyEx(m, m, cv::MORPH_OPEN, kernel);
  }
  return masks;
}

std::vector<ImportedFrame> ImportSunrgbd(const fs::path& src) {
  const fs::path calib_dir = src / "calib";
  if (!fs::is_directory(calib_dir))
    throw Error(fmt::format("{}: missing (expected the SUN RGB-D sample layout, see its README.txt)", calib_dir.string()));
  std::vector<std::string> stems;
  for (const auto& e : fs::directory_iterator(calib_dir))
    if (e.path().extension() == ".txt") stems.push_back(e.path().stem().string());
  if (stems.empty()) throw Error(fmt::format("{}: no calib/N.txt file", calib_dir.string()));
  std::sort(stems.begin(), stems.end());

  std::vector<ImportedFrame> frames;
  for (const std::string& n : stems) {
    const SunrgbdCalib calib = ReadSunrgbdCalib(calib_dir / (n + ".txt"));
    const std::vector<SunrgbdBox> boxes = ReadSunrgbdLabels(src / "label" / (n + ".txt"));
    ImportedFrame f;
    f.name = "sunrgbd_" + n;
    f.source = fmt::format("SUN RGB-D (mmdet3d test sample) frame {}: {}", n, src.string());
    f.frame.rgb = ReadRgb(src / "image" / (n + ".jpg"));
    const cv::Size size = f.frame.rgb.size();
    f.frame.camera = calib.Camera(size.width, size.height);
    f.frame.camera->Validate((calib_dir / (n + ".txt")).string() + ": K");
    f.depth_scale_m = 0.001;
    f.frame.depth_m = ReadDepthPng16(src / "derived" / fmt::format("depth_{}_mm_uint16.png", n), f.depth_scale_m, size);
    const std::vector<cv::Mat> masks = OracleMasks(boxes, calib, *f.frame.camera, f.frame.depth_m);
    for (std::size_t k = 0; k < boxes.size(); ++k) {
      const int id = static_cast<int>(k) + 1;
      f.boxes.push_back(CameraBox(boxes[k], calib, id));
      std::string name = boxes[k].label;
      std::replace(name.begin(), name.end(), '_', ' ');
      f.boxes.back().name = name;
      f.frame.objects.push_back({id, name, "", std::nullopt});
      f.frame.masks[id] = masks[k];
    }
    f.up_camera = calib.UpCamera();
    f.up_source = "dataset: Rtilt (calib line 1)";
    f.notes = {"masks are a 'GT box + depth' oracle: pixels whose depth point lies in the annotated 3D box (grown 3 cm, "
               "bottom raised 3 cm to drop the floor), a pixel in several boxes going to the smallest",
               "no meshes: the pipeline lifts each object from depth",
               "GT boxes are amodal annotations: a depth-lifted box sees only the visible surface"};
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace spatialpin::real
