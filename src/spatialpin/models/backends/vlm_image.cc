#include "spatialpin/models/backends/vlm_image.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <openssl/evp.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/util/error.h"

namespace spatialpin {
namespace {

cv::Mat Shrunk(const cv::Mat& image, int max_side) {
  const int side = std::max(image.cols, image.rows);
  if (max_side <= 0 || side <= max_side) return image;
  const double s = double(max_side) / side;
  const cv::Size size(std::max(1, int(std::lround(image.cols * s))), std::max(1, int(std::lround(image.rows * s))));
  cv::Mat out;
  cv::resize(image, out, size, 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace

VlmImage EncodeVlmImage(const cv::Mat& image, int max_side, VlmImageFormat format, int jpeg_quality) {
  if (image.empty()) throw Error("VLM image: the image is empty");
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3 && image.channels() != 4))
    throw Error(fmt::format("VLM image: expected an 8-bit grey, BGR or BGRA image, got type {}", image.type()));
  cv::Mat pixels = Shrunk(image, max_side);
  std::vector<uchar> buffer;
  VlmImage out;
  bool ok = false;
  if (format == VlmImageFormat::kJpeg) {
    if (pixels.channels() == 4) cv::cvtColor(pixels, pixels, cv::COLOR_BGRA2BGR);  // JPEG has no alpha
    ok = cv::imencode(".jpg", pixels, buffer, {cv::IMWRITE_JPEG_QUALITY, std::clamp(jpeg_quality, 1, 100)});
    out.mime = "image/jpeg";
  } else {
    ok = cv::imencode(".png", pixels, buffer);
    out.mime = "image/png";
  }
  if (!ok) throw Error("VLM image: OpenCV could not encode the image as " + out.mime);
  out.bytes.assign(buffer.begin(), buffer.end());
  return out;
}

VlmImage ShrinkVlmImage(const VlmImage& image, int max_side, const std::string& what) {
  if (max_side <= 0) return image;
  const std::vector<uchar> buffer(image.bytes.begin(), image.bytes.end());
  const cv::Mat decoded = cv::imdecode(buffer, cv::IMREAD_UNCHANGED);
  if (decoded.empty()) throw Error(fmt::format("{}: the {} image bytes do not decode", what, image.mime));
  if (std::max(decoded.cols, decoded.rows) <= max_side) return image;
  return EncodeVlmImage(decoded, max_side, image.mime == "image/jpeg" ? VlmImageFormat::kJpeg : VlmImageFormat::kPng);
}

std::string Base64Encode(std::string_view bytes) {
  std::string out(4 * ((bytes.size() + 2) / 3), '\0');
  const int n = EVP_EncodeBlock(reinterpret_cast<unsigned char*>(out.data()),
                                reinterpret_cast<const unsigned char*>(bytes.data()), int(bytes.size()));
  out.resize(n);
  return out;
}

std::string ImageDataUrl(const VlmImage& image) {
  return "data:" + image.mime + ";base64," + Base64Encode(image.bytes);
}

}  // namespace spatialpin
