#include "spatialpin/geometry/rigid3.h"

namespace spatialpin {

Eigen::Matrix4d Rigid3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = RotationMatrix();
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Rigid3 Rigid3::FromMatrix(const Eigen::Matrix4d& m) {
  return Rigid3(Eigen::Matrix3d(m.topLeftCorner<3, 3>()), Eigen::Vector3d(m.topRightCorner<3, 1>()));
}

Rigid3 Rigid3::Inverse() const {
  const Eigen::Quaterniond inv = rotation.conjugate();
  return Rigid3(inv, -(inv * translation));
}

Rigid3 Rigid3::operator*(const Rigid3& a_from_c) const {
  return Rigid3(rotation * a_from_c.rotation, rotation * a_from_c.translation + translation);
}

Eigen::Matrix4d Sim3::Matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = scale * rotation.toRotationMatrix();
  m.topRightCorner<3, 1>() = translation;
  return m;
}

Sim3 Sim3::Inverse() const {
  const Eigen::Quaterniond inv = rotation.conjugate();
  return Sim3(1.0 / scale, inv, -(inv * translation) / scale);
}

Sim3 Sim3::operator*(const Sim3& a_from_c) const {
  return Sim3(scale * a_from_c.scale, rotation * a_from_c.rotation,
              scale * (rotation * a_from_c.translation) + translation);
}

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

}  // namespace spatialpin
