#include "spatialpin/geometry/rigid3_json.h"

#include <Eigen/Core>

namespace spatialpin {

Rigid3 RigidFromJson(const JsonAt& at) {
  const Eigen::Matrix4d m = at.Matrix(4, 4);
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    at.Fail("must be a rigid 4x4 transform; its bottom row is not [0, 0, 0, 1]");
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if ((r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-4 || r.determinant() < 0)
    at.Fail("must be a rigid 4x4 transform; its rotation part is not orthonormal with determinant +1");
  return Rigid3::FromMatrix(m);
}

}  // namespace spatialpin
