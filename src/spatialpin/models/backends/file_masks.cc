#include "spatialpin/models/backends/file_masks.h"

#include <regex>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include "spatialpin/image/frame_limits.h"
#include "spatialpin/image/image_io.h"
#include "spatialpin/util/bounded_text.h"
#include "spatialpin/util/error.h"

namespace spatialpin {

FileMaskSegmenter::FileMaskSegmenter(std::map<int, cv::Mat> masks) : masks_(std::move(masks)) {}

FileMaskSegmenter FileMaskSegmenter::FromFolder(const std::filesystem::path& masks_dir) {
  if (!std::filesystem::is_directory(masks_dir)) {
    throw Error(fmt::format("file-masks: mask folder {} does not exist", masks_dir.string()));
  }
  static const std::regex kName(R"(obj_(\d+)\.png)");
  std::map<int, std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(masks_dir)) {
    std::smatch m;
    const std::string name = entry.path().filename().string();
    if (std::regex_match(name, m, kName)) files[ToInt(m[1], entry.path().string() + ": object id")] = entry.path();
  }
  if (files.size() > kMaxFrameObjects)  // before reading: each is a full-size image
    throw Error(fmt::format("file-masks: {} holds {} object masks; at most {} objects per frame are supported",
                            masks_dir.string(), files.size(), kMaxFrameObjects));
  std::map<int, cv::Mat> masks;
  for (const auto& [id, path] : files) masks[id] = ReadMask(path);
  if (masks.empty()) {
    throw Error(fmt::format("file-masks: {} holds no obj_<id>.png mask", masks_dir.string()));
  }
  return FileMaskSegmenter(std::move(masks));
}

cv::Mat FileMaskSegmenter::Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const {
  const auto it = masks_.find(prompt.object_id);
  if (it == masks_.end()) {
    throw Error(fmt::format("file-masks: no mask for object id {}", prompt.object_id));
  }
  if (it->second.size() != bgr.size()) {
    throw Error(fmt::format("file-masks: mask of object {} is {}x{}, the image {}x{}", prompt.object_id,
                            it->second.cols, it->second.rows, bgr.cols, bgr.rows));
  }
  cv::Mat mask;
  cv::compare(it->second, 0, mask, cv::CMP_NE);
  return mask;
}

}  // namespace spatialpin
