#pragma once

// Test fixture for RGB-D segmentation and object proposals: a camera looking
// down 35 degrees at a table 1 m ahead, boxes standing on it and flat sheets
// (a magazine) lying on it, ray-cast exactly. Each pixel knows which item it
// sees (`ids`: -1 table, else the item's index), so masks have exact truth.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "spatialpin/geometry/camera.h"

namespace spatialpin::testing {

struct TabletopItem {
  Eigen::Vector3d center_table;  // x right, y away from the camera, z up; z = height of the centre
  Eigen::Vector3d size;          // along the table's x, y, z
  cv::Scalar bgr;
};

struct TabletopScene {
  PinholeCamera camera = PinholeCamera::FromVerticalFov(0.9, 320, 240);
  // table_from_camera: camera 0.6 m above the table, looking down 35 degrees.
  Eigen::Matrix3d table_from_camera_r;
  Eigen::Vector3d camera_in_table{0, -0.8, 0.6};
  std::vector<TabletopItem> items;
  cv::Mat bgr, depth_m, ids;

  TabletopScene() {
    const double down = 35.0 * M_PI / 180.0;
    // Camera axes (x right, y down, z forward) in table coordinates.
    const Eigen::Vector3d x(1, 0, 0), z(0, std::cos(down), -std::sin(down));
    const Eigen::Vector3d y = z.cross(x);
    table_from_camera_r.col(0) = x, table_from_camera_r.col(1) = y, table_from_camera_r.col(2) = z;
  }
  // The table plane in camera coordinates (normal toward the camera).
  Eigen::Vector4d PlaneCamera() const {
    const Eigen::Vector3d n = table_from_camera_r.transpose() * Eigen::Vector3d::UnitZ();
    return {n.x(), n.y(), n.z(), camera_in_table.z()};
  }
  Eigen::Vector3d ToCamera(const Eigen::Vector3d& p_table) const {
    return table_from_camera_r.transpose() * (p_table - camera_in_table);
  }

  void Render() {
    bgr = cv::Mat(camera.height, camera.width, CV_8UC3);
    depth_m = cv::Mat::zeros(camera.height, camera.width, CV_32F);
    ids = cv::Mat(camera.height, camera.width, CV_32S, cv::Scalar(-1));
    for (int v = 0; v < camera.height; ++v)
      for (int u = 0; u < camera.width; ++u) {
        const Eigen::Vector3d ray_cam = camera.BackProject({double(u), double(v)}, 1.0);
        const Eigen::Vector3d d = table_from_camera_r * ray_cam;  // t along it = camera depth
        double best = std::numeric_limits<double>::infinity();
        int hit = -2;
        if (d.z() < 0) best = -camera_in_table.z() / d.z(), hit = -1;
        for (std::size_t i = 0; i < items.size(); ++i) {
          const Eigen::Vector3d lo = items[i].center_table - items[i].size / 2,
                                hi = items[i].center_table + items[i].size / 2;
          double t0 = 0, t1 = best;
          for (int k = 0; k < 3 && t0 <= t1; ++k) {
            if (std::abs(d[k]) < 1e-12) {
              if (camera_in_table[k] < lo[k] || camera_in_table[k] > hi[k]) t0 = t1 + 1;
              continue;
            }
            double a = (lo[k] - camera_in_table[k]) / d[k], b = (hi[k] - camera_in_table[k]) / d[k];
            if (a > b) std::swap(a, b);
            t0 = std::max(t0, a), t1 = std::min(t1, b);
          }
          if (t0 <= t1 && t0 < best) best = t0, hit = int(i);
        }
        if (hit == -2) continue;
        depth_m.at<float>(v, u) = float(best);
        ids.at<int>(v, u) = hit;
        // Table: a chessboard, so colour alone does not separate it.
        const Eigen::Vector3d p = camera_in_table + best * d;
        const bool dark = (int(std::floor(p.x() / 0.08)) + int(std::floor(p.y() / 0.08))) % 2 != 0;
        const cv::Scalar c = hit >= 0 ? items[hit].bgr : (dark ? cv::Scalar(40, 60, 90) : cv::Scalar(200, 210, 220));
        bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(uchar(c[0]), uchar(c[1]), uchar(c[2]));
      }
  }
  cv::Mat Mask(int item) const { return ids == item; }
  cv::Rect Box(int item) const { return cv::boundingRect(Mask(item)); }
  static cv::Rect Grown(const cv::Rect& r, double fraction) {
    const int dx = int(std::lround(r.width * fraction / 2)), dy = int(std::lround(r.height * fraction / 2));
    return {r.x - dx, r.y - dy, r.width + 2 * dx, r.height + 2 * dy};
  }
};

}  // namespace spatialpin::testing
