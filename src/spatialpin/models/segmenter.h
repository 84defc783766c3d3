#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"
#include "spatialpin/geometry/plane_fit.h"
#include "spatialpin/models/model_options.h"

namespace spatialpin {

// What a segmenter is told about the one object it should find. Backends use
// the parts they understand and throw spatialpin::Error naming themselves when
// a part they need is missing.
struct SegmentPrompt {
  int object_id = -1;                  // for backends that look masks up by id
  std::string description;             // "a red mug standing upright"
  std::optional<cv::Rect> box;         // 2D box in pixels
  cv::Mat depth_m;                     // CV_32F metres, 0 = invalid; empty when unknown
  std::optional<PinholeCamera> camera; // needed with depth
  // The support plane in camera coordinates, normal toward the camera; the
  // backend fits one itself when absent.
  std::optional<Plane> support_plane;
  // The other objects' box prompts in the same image (id, box), for backends
  // that assign contested pixels jointly; empty when unknown.
  std::vector<std::pair<int, cv::Rect>> other_boxes;
};

// One object's mask in one image.
// Thread safety: every method is const and may be called from several
// threads at once on one instance (serve and batch share one per process);
// an implementation that holds mutable state guards it itself.
class Segmenter {
 public:
  virtual ~Segmenter() = default;
  virtual std::string Name() const = 0;
  // CV_8U 0/255 mask of the image's size; `bgr` is CV_8UC3.
  virtual cv::Mat Segment(const cv::Mat& bgr, const SegmentPrompt& prompt) const = 0;
};


}  // namespace spatialpin
