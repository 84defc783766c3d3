#pragma once

#include <string>

#include <Eigen/Core>

namespace spatialpin {

// Pinhole camera in the OpenCV convention: x right, y down, z forward. Pixel
// (u, v) counts from the top-left corner with pixel centres at integer
// coordinates, so column i spans [i - 0.5, i + 0.5). Depth is the
// perpendicular distance to the image plane (camera z), not the ray length.
struct PinholeCamera {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;

  // f = H / (2 tan(fov_v / 2)), principal point at the image centre.
  static PinholeCamera FromVerticalFov(double fov_v_rad, int width, int height);
  static PinholeCamera FromK(const Eigen::Matrix3d& k, int width, int height);

  Eigen::Matrix3d K() const;
  double VerticalFov() const;    // radians
  double HorizontalFov() const;  // radians

  // Pixel of a camera-frame point (z > 0 expected).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const;
  // Camera-frame point at pixel (u, v) with perpendicular depth z.
  Eigen::Vector3d BackProject(const Eigen::Vector2d& uv, double depth_m) const;
  // Unit direction of the ray through pixel (u, v).
  Eigen::Vector3d Ray(const Eigen::Vector2d& uv) const;

  bool InImage(const Eigen::Vector2d& uv) const;
  // Same intrinsics for an image resized by (sx, sy).
  PinholeCamera Scaled(double sx, double sy) const;
  // The camera of the sub-image `width` x `height` whose top-left pixel is (x0, y0).
  PinholeCamera Cropped(int x0, int y0, int width, int height) const;
  // Throws spatialpin::Error naming `what` when the size or focal lengths are
  // not usable. Sub-image cameras (crops) may have any principal point.
  void ValidateIntrinsics(const std::string& what) const;
  // ValidateIntrinsics, and a principal point that fits the image: for K a
  // user gave, where a far-off point means K belongs to another resolution.
  void Validate(const std::string& what) const;
};

}  // namespace spatialpin
