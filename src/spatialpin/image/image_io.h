#pragma once

#include <filesystem>
#include <map>
#include <optional>

#include <opencv2/core.hpp>

namespace spatialpin {

// Image, depth and mask files. Every reader throws spatialpin::Error naming
// the file and the problem: missing, unreadable or corrupt, wrong bit depth
// or channel count, or a size other than `expected_size` when one is given.
// Writers replace the file atomically (temp name, then rename).

// Colour image (PNG, JPEG, anything imgcodecs decodes) as CV_8UC3 BGR.
// Grey inputs are replicated to three channels, an alpha channel is dropped,
// 16-bit inputs are scaled to 8 bits, and a JPEG's EXIF orientation is applied
// (OpenCV's IMREAD_COLOR rules).
cv::Mat ReadRgb(const std::filesystem::path& path, std::optional<cv::Size> expected_size = std::nullopt);
// Writes CV_8UC3 BGR (or CV_8UC1 grey); the format follows the extension (.png, .jpg).
void WriteRgb(const std::filesystem::path& path, const cv::Mat& bgr);

// Depth as CV_32F metres with 0 = invalid; NaN, inf and negative values become 0.
// A 16-bit single-channel PNG times `scale_m` metres per unit (0.001 for mm,
// 0.0001 for YCB-V); 0 stays invalid.
cv::Mat ReadDepthPng16(const std::filesystem::path& path, double scale_m,
                       std::optional<cv::Size> expected_size = std::nullopt);
// A float32 single-channel TIFF in metres.
cv::Mat ReadDepthTiff(const std::filesystem::path& path, std::optional<cv::Size> expected_size = std::nullopt);
// By extension: .png -> ReadDepthPng16 with `png_scale_m`, .tif/.tiff -> ReadDepthTiff.
cv::Mat ReadDepth(const std::filesystem::path& path, double png_scale_m,
                  std::optional<cv::Size> expected_size = std::nullopt);
// Writes CV_32F metres as 16-bit PNG units of `scale_m`, rounded; invalid
// (0, NaN, inf, negative) pixels are written as 0. A depth beyond
// 65535 * scale_m is an error rather than silently clipped.
void WriteDepthPng16(const std::filesystem::path& path, const cv::Mat& depth_m, double scale_m);
// Writes CV_32F metres losslessly as float32 TIFF (invalid pixels as 0).
void WriteDepthTiff(const std::filesystem::path& path, const cv::Mat& depth_m);
// Returns a copy of CV_32F depth with every NaN, inf or negative pixel set to 0.
cv::Mat SanitizeDepth(const cv::Mat& depth_m);

// A binary mask as CV_8U 0/255: any nonzero pixel is inside. Grey (8 or
// 16-bit) and colour PNGs are accepted (a pixel is inside when any colour
// channel is nonzero; alpha is ignored).
cv::Mat ReadMask(const std::filesystem::path& path, std::optional<cv::Size> expected_size = std::nullopt);
// Writes a mask as 8-bit PNG 0/255 (nonzero input = 255).
void WriteMask(const std::filesystem::path& path, const cv::Mat& mask);
// An index image (8 or 16-bit single channel, pixel value = id + 1, 0 =
// background) split into one CV_8U 0/255 mask per id present.
std::map<int, cv::Mat> ReadIndexMasks(const std::filesystem::path& path,
                                      std::optional<cv::Size> expected_size = std::nullopt);

}  // namespace spatialpin
