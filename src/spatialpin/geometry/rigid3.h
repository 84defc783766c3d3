#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace spatialpin {

// A rigid transform b_from_a: maps points expressed in frame a into frame b.
// Compose left to right: world_from_object = world_from_camera * camera_from_object.
struct Rigid3 {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Rigid3() = default;
  Rigid3(const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : rotation(q.normalized()), translation(t) {}
  Rigid3(const Eigen::Matrix3d& r, const Eigen::Vector3d& t) : rotation(Eigen::Quaterniond(r).normalized()), translation(t) {}

  static Rigid3 Identity() { return {}; }

  Eigen::Matrix3d RotationMatrix() const { return rotation.toRotationMatrix(); }
  Eigen::Matrix4d Matrix() const;
  static Rigid3 FromMatrix(const Eigen::Matrix4d& m);

  Rigid3 Inverse() const;
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_a) const { return rotation * p_a + translation; }
  Rigid3 operator*(const Rigid3& a_from_c) const;
};

// A similarity b_from_a: p_b = scale * R * p_a + t.
struct Sim3 {
  double scale = 1.0;
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  Sim3() = default;
  Sim3(double s, const Eigen::Quaterniond& q, const Eigen::Vector3d& t) : scale(s), rotation(q.normalized()), translation(t) {}
  explicit Sim3(const Rigid3& r) : rotation(r.rotation), translation(r.translation) {}

  Eigen::Matrix4d Matrix() const;
  Sim3 Inverse() const;
  Rigid3 RigidPart() const { return Rigid3(rotation, translation); }
  Eigen::Vector3d operator*(const Eigen::Vector3d& p_a) const { return scale * (rotation * p_a) + translation; }
  Sim3 operator*(const Sim3& a_from_c) const;
};

// Angle in radians between two rotations.
double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace spatialpin
