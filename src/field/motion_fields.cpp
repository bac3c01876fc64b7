#include "field/motion_fields.h"

#include <cmath>

#include "core/errors.h"

namespace vfsd {

namespace {
Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& d) {
  const Eigen::Vector3d helper =
      std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return (helper - helper.dot(d) * d).normalized();
}
}  // namespace

MotionField MotionField::from_motion(const RigidMotion& motion) {
  VFSD_ASSERT(!motion.is_identity());
  MotionField f;
  f.centre = motion.centre;
  if (motion.kind == RigidMotion::Kind::Translation) {
    f.kind = FieldKind::Translation;
    f.magnitude = motion.offset.norm();
    f.direction = motion.offset / f.magnitude;
    f.u = any_perpendicular(f.direction);
    f.w = f.direction.cross(f.u);
  } else {
    f.kind = FieldKind::Rotation;
    f.direction = motion.axis;
    f.magnitude = motion.angle;
  }
  return f;
}

MotionField MotionField::quadratic_twist(const RigidMotion& rotation, double s_h) {
  VFSD_CHECK(rotation.kind == RigidMotion::Kind::Rotation, "quadratic twist needs a rotation motion");
  VFSD_CHECK(std::abs(s_h) > 1e-12, "quadratic twist: the inner polygon's barycentre lies on the joint's ",
             "plane perpendicular to the axis (s_h = ", s_h, "); the twist speed 4βs cannot be normalised");
  MotionField f;
  f.kind = FieldKind::QuadraticTwist;
  f.centre = rotation.centre;
  f.direction = rotation.axis;
  f.magnitude = rotation.angle / (4.0 * s_h);
  return f;
}

MotionField MotionField::with_u(const Eigen::Vector3d& u_new) const {
  MotionField f = *this;
  f.u = (u_new - u_new.dot(direction) * direction).normalized();
  f.w = direction.cross(f.u);
  return f;
}

ScalarPair evaluate_scalar_pair(const MotionField& field, const Eigen::Vector3d& x) {
  ScalarPair p;
  const Eigen::Vector3d y = x - field.centre;
  const Eigen::Vector3d& a = field.direction;
  switch (field.kind) {
    case FieldKind::Translation:
      p.e = field.magnitude * field.u.dot(y);
      p.f = field.w.dot(y);
      p.grad_e = field.magnitude * field.u;
      p.grad_f = field.w;
      break;
    case FieldKind::Rotation: {
      const double s = a.dot(y);
      const Eigen::Vector3d yp = y - s * a;
      p.e = 0.5 * field.magnitude * s;
      p.f = yp.squaredNorm();
      p.grad_e = 0.5 * field.magnitude * a;
      p.grad_f = 2.0 * yp;
      p.hess_f = 2.0 * (Eigen::Matrix3d::Identity() - a * a.transpose());
      break;
    }
    case FieldKind::QuadraticTwist: {
      const double s = a.dot(y);
      const Eigen::Vector3d yp = y - s * a;
      p.e = field.magnitude * s * s;
      p.f = yp.squaredNorm();
      p.grad_e = 2.0 * field.magnitude * s * a;
      p.grad_f = 2.0 * yp;
      p.hess_e = 2.0 * field.magnitude * a * a.transpose();
      p.hess_f = 2.0 * (Eigen::Matrix3d::Identity() - a * a.transpose());
      break;
    }
  }
  return p;
}

}  // namespace vfsd
