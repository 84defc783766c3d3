#pragma once

// Test fixture shared by the segmentation tests: a camera facing a wall-like
// "table" at 2 m, an object rectangle at 1.5 m and an occluder in front of
// its right part at 1 m. Exact depth, distinct flat colours.

#include <opencv2/core.hpp>

#include "spatialpin/geometry/camera.h"

namespace spatialpin::testing {

struct FrontoScene {
  PinholeCamera camera = PinholeCamera::FromVerticalFov(1.0, 320, 240);
  cv::Rect object{100, 60, 80, 80};    // z = 1.5 m, amodal extent
  cv::Rect occluder{150, 85, 60, 30};  // z = 1.0 m, in front of the object's right part
  cv::Mat bgr, depth_m;
  cv::Mat object_visible, object_amodal, occluder_mask;

  FrontoScene() {
    bgr = cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(90, 140, 170));
    depth_m = cv::Mat(camera.height, camera.width, CV_32FC1, cv::Scalar(2.0f));
    bgr(object).setTo(cv::Scalar(20, 20, 200));
    depth_m(object).setTo(1.5f);
    bgr(occluder).setTo(cv::Scalar(200, 60, 20));
    depth_m(occluder).setTo(1.0f);
    object_amodal = cv::Mat::zeros(bgr.size(), CV_8UC1);
    object_amodal(object).setTo(255);
    occluder_mask = cv::Mat::zeros(bgr.size(), CV_8UC1);
    occluder_mask(occluder).setTo(255);
    object_visible = object_amodal & ~occluder_mask;
  }
};

inline double MaskIoU(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 1.0;
}

}  // namespace spatialpin::testing
