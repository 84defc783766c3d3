#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "spatialpin/eval/real/real_frame.h"
#include "spatialpin/geometry/camera.h"

namespace spatialpin::real {

// SUN RGB-D calibration (calib/N.txt, votenet/mmdet3d export): line 1 Rtilt,
// line 2 K, each 9 numbers in column-major order. K's principal point is in
// MATLAB's 1-based pixels; ours has pixel centres at 0-based integers, so
// cx, cy are one less. Rtilt maps the camera's "depth frame" (x right, y
// forward, z up of the camera) to the upright, gravity-aligned frame
// (z = up): p_upright = Rtilt * p_depth.
struct SunrgbdCalib {
  Eigen::Matrix3d upright_from_depth = Eigen::Matrix3d::Identity();  // Rtilt
  Eigen::Matrix3d k_1based = Eigen::Matrix3d::Identity();            // as in the file
  PinholeCamera Camera(int width, int height) const;                // 0-based
  // OpenCV camera coordinates (x right, y down, z forward) of an upright point.
  Eigen::Matrix3d CameraFromUpright() const;
  Eigen::Vector3d UpCamera() const { return CameraFromUpright().col(2); }
};
SunrgbdCalib ReadSunrgbdCalib(const std::filesystem::path& path);

// One label line: "class x y w h cx cy cz w l h o1 o2": a 2D box, the 3D
// centre in the upright frame, HALF sizes (w across, l along the heading, h
// up) and the heading direction; heading = -atan2(o2, o1) and the box turns
// by -heading about up (mmdet3d's sunrgbd_utils convention).
struct SunrgbdBox {
  std::string label;
  Eigen::Vector3d center_upright = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size = Eigen::Vector3d::Zero();  // along the box's x (heading), y, z (up)
  double heading_rad = 0;
  Eigen::Matrix3d UprightFromBox() const;  // rotation about up by -heading
};
std::vector<SunrgbdBox> ReadSunrgbdLabels(const std::filesystem::path& path);

// The box in the OpenCV camera frame, full sizes along its x, y, z.
GtBox CameraBox(const SunrgbdBox& box, const SunrgbdCalib& calib, int id);

// The "GT box + depth" oracle segmentation (SUN RGB-D has no instance masks):
// a pixel belongs to a box when its back-projected depth point lies inside
// the box grown by `grow_m` on every face but the bottom, which is raised by
// `bottom_trim_m` so that the floor or the surface the object stands on stays
// out. A pixel inside several boxes goes to the smallest (a lamp on a night
// stand inside a bed's box). Each mask is then closed and opened (7 px
// ellipse) to fill depth holes and drop specks. Returns one CV_8U 0/255 mask per box, in order.
std::vector<cv::Mat> OracleMasks(const std::vector<SunrgbdBox>& boxes, const SunrgbdCalib& calib,
                                 const PinholeCamera& camera, const cv::Mat& depth_m, double grow_m = 0.03,
                                 double bottom_trim_m = 0.03);

// Every calib/N.txt of the mmdet3d SUN RGB-D sample in
// ../shared/data/real/sunrgbd-4frames (README.txt there), as frames
// "sunrgbd_N": image/N.jpg, derived/depth_N_mm_uint16.png (mm), K (0-based),
// gravity from Rtilt, label/N.txt boxes as objects 1..n with oracle masks
// and no meshes (the pipeline then lifts them from depth).
std::vector<ImportedFrame> ImportSunrgbd(const std::filesystem::path& src_dir);

}  // namespace spatialpin::real
