#include "spatialpin/image/image_io.h"

#include <cctype>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "spatialpin/image/frame_limits.h"
#include "spatialpin/util/file_bytes.h"
#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

std::string Describe(const cv::Mat& m) {
  static const char* kDepthNames[] = {"8-bit", "8-bit signed", "16-bit", "16-bit signed",
                                      "32-bit int", "float32", "float64", "float16"};
  return fmt::format("{} {}-channel", kDepthNames[m.depth()], m.channels());
}

cv::Mat Decode(const std::filesystem::path& path, int flags) {
  const std::string bytes = ReadFileBytes(path);
  if (bytes.empty()) throw Error(fmt::format("{}: file is empty", path.string()));
  cv::Mat image;
  try {
    image = cv::imdecode(cv::Mat(1, static_cast<int>(bytes.size()), CV_8U, const_cast<char*>(bytes.data())), flags);
  } catch (const cv::Exception& e) {
    throw Error(fmt::format("{}: cannot be decoded as an image: {}", path.string(), e.what()));
  }
  if (image.empty())
    throw Error(fmt::format("{}: cannot be decoded as an image (corrupt or unsupported format)", path.string()));
  return image;
}

void CheckSize(const cv::Mat& m, const std::optional<cv::Size>& expected, const std::filesystem::path& path) {
  if (expected && m.size() != *expected)
    throw Error(fmt::format("{}: image is {}x{} but {}x{} was expected (the size of the RGB image)", path.string(),
                            m.cols, m.rows, expected->width, expected->height));
}

void Encode(const std::filesystem::path& path, const cv::Mat& image, const std::vector<int>& params = {}) {
  std::vector<uchar> buffer;
  bool ok = false;
  try {
    ok = cv::imencode(path.extension().string(), image, buffer, params);
  } catch (const cv::Exception& e) {
    throw Error(fmt::format("{}: cannot encode a {} image: {}", path.string(), Describe(image), e.what()));
  }
  if (!ok) throw Error(fmt::format("{}: cannot encode a {} image", path.string(), Describe(image)));
  WriteFileAtomic(path, std::string_view(reinterpret_cast<const char*>(buffer.data()), buffer.size()));
}

void RequireDepthInput(const cv::Mat& depth_m, const std::filesystem::path& path) {
  if (depth_m.empty() || depth_m.type() != CV_32FC1)
    throw Error(fmt::format("{}: depth to write must be a non-empty float32 single-channel image in metres",
                            path.string()));
}

std::string Lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

cv::Mat ReadRgb(const std::filesystem::path& path, std::optional<cv::Size> expected_size) {
  cv::Mat image = Decode(path, cv::IMREAD_COLOR);
  CheckSize(image, expected_size, path);
  return image;
}

void WriteRgb(const std::filesystem::path& path, const cv::Mat& bgr) {
  if (bgr.empty() || bgr.depth() != CV_8U || (bgr.channels() != 3 && bgr.channels() != 1))
    throw Error(fmt::format("{}: colour image to write must be non-empty 8-bit BGR or grey, got {}", path.string(),
                            bgr.empty() ? "an empty image" : Describe(bgr)));
  Encode(path, bgr);
}

cv::Mat SanitizeDepth(const cv::Mat& depth_m) {
  CV_Assert(depth_m.type() == CV_32FC1);
  cv::Mat out = depth_m.clone();
  out.forEach<float>([](float& d, const int*) {
    if (!std::isfinite(d) || d < 0) d = 0;
  });
  return out;
}

cv::Mat ReadDepthPng16(const std::filesystem::path& path, double scale_m, std::optional<cv::Size> expected_size) {
  if (!(scale_m > 0) || !std::isfinite(scale_m))
    throw Error(fmt::format("{}: depth scale {} m per unit must be positive", path.string(), scale_m));
  const cv::Mat raw = Decode(path, cv::IMREAD_UNCHANGED);
  if (raw.type() != CV_16UC1)
    throw Error(fmt::format("{}: depth PNG must be 16-bit single-channel, got {}", path.string(), Describe(raw)));
  CheckSize(raw, expected_size, path);
  cv::Mat depth;
  raw.convertTo(depth, CV_32F, scale_m);
  return depth;
}

cv::Mat ReadDepthTiff(const std::filesystem::path& path, std::optional<cv::Size> expected_size) {
  const cv::Mat raw = Decode(path, cv::IMREAD_UNCHANGED);
  if (raw.type() != CV_32FC1)
    throw Error(fmt::format("{}: depth TIFF must be float32 single-channel metres, got {}", path.string(),
                            Describe(raw)));
  CheckSize(raw, expected_size, path);
  return SanitizeDepth(raw);
}

cv::Mat ReadDepth(const std::filesystem::path& path, double png_scale_m, std::optional<cv::Size> expected_size) {
  const std::string ext = Lower(path.extension().string());
  if (ext == ".png") return ReadDepthPng16(path, png_scale_m, expected_size);
  if (ext == ".tif" || ext == ".tiff") return ReadDepthTiff(path, expected_size);
  throw Error(fmt::format("{}: depth must be a 16-bit .png or a float32 .tiff", path.string()));
}

void WriteDepthPng16(const std::filesystem::path& path, const cv::Mat& depth_m, double scale_m) {
  RequireDepthInput(depth_m, path);
  if (!(scale_m > 0) || !std::isfinite(scale_m))
    throw Error(fmt::format("{}: depth scale {} m per unit must be positive", path.string(), scale_m));
  const cv::Mat clean = SanitizeDepth(depth_m);
  double max_m = 0;
  cv::minMaxLoc(clean, nullptr, &max_m);
  const double max_units = std::numeric_limits<uint16_t>::max();
  if (std::round(max_m / scale_m) > max_units)
    throw Error(fmt::format("{}: depth {:.4f} m exceeds the 16-bit range {:.4f} m at {} m per unit; use a larger scale",
                            path.string(), max_m, max_units * scale_m, scale_m));
  cv::Mat units;
  clean.convertTo(units, CV_16U, 1.0 / scale_m);  // convertTo rounds to nearest
  Encode(path, units);
}

void WriteDepthTiff(const std::filesystem::path& path, const cv::Mat& depth_m) {
  RequireDepthInput(depth_m, path);
  Encode(path, SanitizeDepth(depth_m));
}

cv::Mat ReadMask(const std::filesystem::path& path, std::optional<cv::Size> expected_size) {
  cv::Mat raw = Decode(path, cv::IMREAD_UNCHANGED);
  CheckSize(raw, expected_size, path);
  if (raw.channels() == 2 || raw.channels() > 4)
    throw Error(fmt::format("{}: mask must be grey or colour, got {}", path.string(), Describe(raw)));
  std::vector<cv::Mat> channels;
  cv::split(raw, channels);
  if (channels.size() == 4) channels.pop_back();  // alpha says nothing about the object
  cv::Mat mask = cv::Mat::zeros(raw.size(), CV_8U);
  for (const cv::Mat& c : channels) mask |= (c != 0);
  return mask;
}

void WriteMask(const std::filesystem::path& path, const cv::Mat& mask) {
  if (mask.empty() || mask.channels() != 1)
    throw Error(fmt::format("{}: mask to write must be a non-empty single-channel image", path.string()));
  cv::Mat binary = mask != 0;
  Encode(path, binary);
}

std::map<int, cv::Mat> ReadIndexMasks(const std::filesystem::path& path, std::optional<cv::Size> expected_size) {
  const cv::Mat raw = Decode(path, cv::IMREAD_UNCHANGED);
  if (raw.channels() != 1 || (raw.depth() != CV_8U && raw.depth() != CV_16U))
    throw Error(fmt::format("{}: index mask must be 8 or 16-bit single-channel (value = id + 1), got {}",
                            path.string(), Describe(raw)));
  CheckSize(raw, expected_size, path);
  cv::Mat index;
  raw.convertTo(index, CV_32S);
  std::vector<bool> present(65536, false);
  std::size_t ids = 0;
  for (int r = 0; r < index.rows; ++r)
    for (int c = 0; c < index.cols; ++c)
      if (const int v = index.at<int>(r, c); v != 0 && !present[v]) {
        present[v] = true;
        ++ids;
      }
  if (ids > kMaxFrameObjects)
    throw Error(fmt::format("{}: index mask holds {} object ids; at most {} objects per frame are supported",
                            path.string(), ids, kMaxFrameObjects));
  std::map<int, cv::Mat> masks;
  for (int r = 0; r < index.rows; ++r) {
    const int* row = index.ptr<int>(r);
    for (int c = 0; c < index.cols; ++c) {
      if (row[c] == 0) continue;
      auto [it, inserted] = masks.try_emplace(row[c] - 1);
      if (inserted) it->second = cv::Mat::zeros(index.size(), CV_8U);
      it->second.at<uchar>(r, c) = 255;
    }
  }
  return masks;
}

}  // namespace spatialpin
