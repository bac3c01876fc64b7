#include "field/deformation_field.h"

#include "core/errors.h"
#include "field/blended_velocity.h"

namespace vfsd {

DeformationField::DeformationField(PolygonDistance inner, PolygonDistance outer, BlendParams params,
                                   RigidMotion motion, MotionField field)
    : inner_(std::move(inner)), outer_(std::move(outer)), params_(params), motion_(motion), field_(field) {
  VFSD_CHECK(params_.t_inner > 0 && params_.t_outer > 0, "thresholds must be > 0, got t_i = ",
             params_.t_inner, ", t_o = ", params_.t_outer);
  VFSD_CHECK(params_.w_inner > 0 && params_.w_outer > 0, "weights must be > 0, got w_i = ",
             params_.w_inner, ", w_o = ", params_.w_outer);
  VFSD_CHECK(!motion_.is_identity(), "deformation field: the motion is the identity");
}

DistanceValue DeformationField::inner_distance(const Eigen::Vector3d& x, double t, bool with_hessian) const {
  if (motion_.kind == RigidMotion::Kind::Translation) {
    return inner_.evaluate(x - t * motion_.offset, with_hessian);
  }
  const Eigen::Matrix3d R = motion_.rotation_at(t);
  const Eigen::Vector3d x0 = R.transpose() * (x - motion_.centre) + motion_.centre;
  DistanceValue d = inner_.evaluate(x0, with_hessian);
  d.gradient = R * d.gradient;
  if (with_hessian) d.hessian = R * d.hessian * R.transpose();
  return d;
}

BlendValue DeformationField::blend(const Eigen::Vector3d& x, double t, bool with_hessian) const {
  const DistanceValue di = inner_distance(x, t, with_hessian);
  const DistanceValue dd = outer_.evaluate(x, with_hessian);
  return vfsd::blend(di, dd, params_, with_hessian);
}

FieldState DeformationField::evaluate(const Eigen::Vector3d& x, double t) const {
  FieldState s;
  const DistanceValue di = inner_distance(x, t, false);
  const DistanceValue dd = outer_.evaluate(x, false);
  s.delta_inner = di.value - params_.t_inner;
  s.delta_outer = dd.value - params_.t_outer;
  s.blend = vfsd::blend(di, dd, params_, false);
  switch (field_.kind) {
    case FieldKind::Translation:
      s.velocity = translation_velocity(field_, x, s.blend.b, s.blend.gradient);
      break;
    case FieldKind::Rotation:
      s.velocity = rotation_velocity(field_, x, s.blend.b, s.blend.gradient);
      break;
    case FieldKind::QuadraticTwist:
      s.velocity = blended_velocity(evaluate_scalar_pair(field_, x), s.blend);
      break;
  }
  return s;
}

Eigen::Vector3d DeformationField::velocity(const Eigen::Vector3d& x, double t) const {
  return evaluate(x, t).velocity;
}

Eigen::Matrix3d DeformationField::jacobian(const Eigen::Vector3d& x, double t) const {
  return blended_jacobian(evaluate_scalar_pair(field_, x), blend(x, t, true));
}

}  // namespace vfsd
