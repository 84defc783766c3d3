#include "spatialpin/geometry/camera.h"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "spatialpin/util/error.h"

namespace spatialpin {

PinholeCamera PinholeCamera::FromVerticalFov(double fov_v_rad, int width, int height) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fy = height / (2.0 * std::tan(fov_v_rad / 2.0));
  c.fx = c.fy;
  c.cx = (width - 1) / 2.0;
  c.cy = (height - 1) / 2.0;
  return c;
}

PinholeCamera PinholeCamera::FromK(const Eigen::Matrix3d& k, int width, int height) {
  PinholeCamera c;
  c.fx = k(0, 0);
  c.fy = k(1, 1);
  c.cx = k(0, 2);
  c.cy = k(1, 2);
  c.width = width;
  c.height = height;
  return c;
}

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

double PinholeCamera::VerticalFov() const { return 2.0 * std::atan(height / (2.0 * fy)); }
double PinholeCamera::HorizontalFov() const { return 2.0 * std::atan(width / (2.0 * fx)); }

Eigen::Vector2d PinholeCamera::Project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d PinholeCamera::BackProject(const Eigen::Vector2d& uv, double depth_m) const {
  return {(uv.x() - cx) / fx * depth_m, (uv.y() - cy) / fy * depth_m, depth_m};
}

Eigen::Vector3d PinholeCamera::Ray(const Eigen::Vector2d& uv) const {
  return BackProject(uv, 1.0).normalized();
}

bool PinholeCamera::InImage(const Eigen::Vector2d& uv) const {
  return uv.x() >= -0.5 && uv.y() >= -0.5 && uv.x() < width - 0.5 && uv.y() < height - 0.5;
}

PinholeCamera PinholeCamera::Scaled(double sx, double sy) const {
  PinholeCamera c = *this;
  c.fx *= sx;
  c.fy *= sy;
  // Pixel centres sit at integers, so the principal point maps through the
  // continuous coordinate (u + 0.5) * s - 0.5.
  c.cx = (cx + 0.5) * sx - 0.5;
  c.cy = (cy + 0.5) * sy - 0.5;
  c.width = static_cast<int>(std::lround(width * sx));
  c.height = static_cast<int>(std::lround(height * sy));
  return c;
}

PinholeCamera PinholeCamera::Cropped(int x0, int y0, int w, int h) const {
  PinholeCamera c = *this;
  c.cx -= x0;
  c.cy -= y0;
  c.width = w;
  c.height = h;
  return c;
}

void PinholeCamera::ValidateIntrinsics(const std::string& what) const {
  if (width <= 0 || height <= 0)
    throw Error(fmt::format("{}: image size {}x{} is not positive", what, width, height));
  if (!(fx > 0) || !(fy > 0) || !std::isfinite(fx) || !std::isfinite(fy))
    throw Error(fmt::format("{}: focal lengths fx={} fy={} must be positive and finite", what, fx, fy));
  if (!std::isfinite(cx) || !std::isfinite(cy))
    throw Error(fmt::format("{}: principal point ({}, {}) is not finite", what, cx, cy));
}

void PinholeCamera::Validate(const std::string& what) const {
  ValidateIntrinsics(what);
  // A principal point far outside the image means K belongs to another size.
  if (cx < -0.25 * width || cx > 1.25 * width || cy < -0.25 * height || cy > 1.25 * height)
    throw Error(fmt::format("{}: principal point ({}, {}) does not fit a {}x{} image; is K for another resolution?",
                            what, cx, cy, width, height));
}

}  // namespace spatialpin
