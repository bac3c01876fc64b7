#include "field/central_field.h"

#include "core/errors.h"

namespace vfsd {

CentralField::CentralField(DeformationField stage_a, DeformationField stage_b, RigidMotion central)
    : a_(std::move(stage_a)), b_(std::move(stage_b)), c_(central) {
  VFSD_CHECK(!c_.is_identity(), "central field: the central motion must not be the identity");
  if (c_.kind == RigidMotion::Kind::Rotation) omega_ = c_.angle * c_.axis;
}

Eigen::Vector3d CentralField::central_velocity(const Eigen::Vector3d& x) const {
  // d/dt C_t(x₀) at x = C_t(x₀): θ â × (x − c) for the rotation, D for the translation (docs/method.md §4j).
  if (c_.kind == RigidMotion::Kind::Rotation) return omega_.cross(x - c_.centre);
  return c_.offset;
}

Eigen::Vector3d CentralField::velocity(const Eigen::Vector3d& x, double t, CentralSide side) const {
  if (side == CentralSide::Outer) return b_.velocity(x, t);
  const Eigen::Vector3d y = c_.apply_inverse(x, t);  // stage A's frame: the central polygon at rest
  return central_velocity(x) + c_.rotation_at(t) * a_.velocity(y, t);
}

Eigen::Matrix3d CentralField::jacobian(const Eigen::Vector3d& x, double t, CentralSide side) const {
  if (side == CentralSide::Outer) return b_.jacobian(x, t);
  Eigen::Matrix3d w;  // J of ω × (x − c): the skew matrix [ω]×
  w << 0, -omega_.z(), omega_.y(), omega_.z(), 0, -omega_.x(), -omega_.y(), omega_.x(), 0;
  const Eigen::Matrix3d R = c_.rotation_at(t);
  return w + R * a_.jacobian(c_.apply_inverse(x, t), t) * R.transpose();
}

double CentralField::central_delta(const Eigen::Vector3d& x, double t) const {
  return b_.inner_distance(x, t, false).value - b_.params().t_inner;
}

}  // namespace vfsd
