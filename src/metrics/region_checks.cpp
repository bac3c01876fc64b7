#include "metrics/region_checks.h"

#include <Eigen/SVD>

#include "core/errors.h"

namespace vfsd {

Eigen::Isometry3d best_rigid_fit(const Positions& rest, const Positions& deformed, const std::vector<int>& vertices) {
  VFSD_CHECK(!vertices.empty(), "best_rigid_fit: no vertices");
  Eigen::Vector3d c0 = Eigen::Vector3d::Zero(), c1 = Eigen::Vector3d::Zero();
  for (int v : vertices) {
    c0 += rest.row(v).transpose();
    c1 += deformed.row(v).transpose();
  }
  c0 /= static_cast<double>(vertices.size());
  c1 /= static_cast<double>(vertices.size());
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (int v : vertices) H += (rest.row(v).transpose() - c0) * (deformed.row(v).transpose() - c1).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1.0;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = c1 - R * c0;
  return T;
}

double rigidity_error(const Positions& rest, const Positions& deformed, const std::vector<int>& vertices, double scale) {
  VFSD_CHECK(scale > 0.0, "rigidity_error: scale must be > 0, got ", scale);
  const Eigen::Isometry3d T = best_rigid_fit(rest, deformed, vertices);
  double e = 0.0;
  for (int v : vertices) e = std::max(e, (T * Eigen::Vector3d(rest.row(v).transpose()) - deformed.row(v).transpose()).norm());
  return e / scale;
}

double max_displacement(const Positions& rest, const Positions& deformed, const std::vector<int>& vertices, double scale) {
  VFSD_CHECK(scale > 0.0, "max_displacement: scale must be > 0, got ", scale);
  double e = 0.0;
  for (int v : vertices) e = std::max(e, (deformed.row(v) - rest.row(v)).norm());
  return e / scale;
}

}  // namespace vfsd
