#pragma once

#include <filesystem>
#include <map>

#include "spatialpin/models/segmenter.h"

namespace spatialpin {

// Masks the user already has: looked up by the prompt's object id.
class FileMaskSegmenter : public Segmenter {
 public:
  explicit FileMaskSegmenter(std::map<int, cv::Mat> masks);
  // Reads every masks_dir/obj_<id>.png (any nonzero = inside). Throws
  // spatialpin::Error when the folder is missing or holds no such file.
  static FileMaskSegmenter FromFolder(const std::filesystem::path& masks_dir);

  std::string Name() const override { return "file-masks"; }
  // Throws spatialpin::Error when no mask has the prompt's id or its size
  // differs from the image.
  cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const override;

 private:
  std::map<int, cv::Mat> masks_;
};

}  // namespace spatialpin
