#include "field/rigid_motion.h"

#include <Eigen/Geometry>
#include <cmath>

#include "core/errors.h"

namespace vfsd {

RigidMotion RigidMotion::rotation(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& centre) {
  const double n = axis.norm();
  VFSD_CHECK(std::isfinite(n) && n > 1e-300, "rotation axis must be non-zero and finite, got (", axis.x(),
             ", ", axis.y(), ", ", axis.z(), ")");
  VFSD_CHECK(std::isfinite(angle), "rotation angle must be finite, got ", angle);
  VFSD_CHECK(centre.allFinite(), "rotation centre must be finite");
  RigidMotion m;
  m.centre = centre;
  m.axis = axis / n;
  m.angle = angle;
  m.kind = angle == 0.0 ? Kind::Identity : Kind::Rotation;
  return m;
}

RigidMotion RigidMotion::translation(const Eigen::Vector3d& offset, const Eigen::Vector3d& centre) {
  VFSD_CHECK(offset.allFinite(), "translation offset must be finite");
  VFSD_CHECK(centre.allFinite(), "translation centre must be finite");
  RigidMotion m;
  m.centre = centre;
  m.offset = offset;
  m.kind = offset.isZero(0.0) ? Kind::Identity : Kind::Translation;
  return m;
}

Eigen::Matrix3d RigidMotion::rotation_at(double t) const {
  if (kind != Kind::Rotation) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(t * angle, axis).toRotationMatrix();
}

Eigen::Vector3d RigidMotion::apply(const Eigen::Vector3d& x, double t) const {
  switch (kind) {
    case Kind::Identity: return x;
    case Kind::Translation: return x + t * offset;
    case Kind::Rotation: return rotation_at(t) * (x - centre) + centre;
  }
  return x;
}

Eigen::Vector3d RigidMotion::apply_inverse(const Eigen::Vector3d& x, double t) const {
  switch (kind) {
    case Kind::Identity: return x;
    case Kind::Translation: return x - t * offset;
    case Kind::Rotation: return rotation_at(t).transpose() * (x - centre) + centre;
  }
  return x;
}

RigidMotion RigidMotion::scaled(double lambda) const {
  RigidMotion m = *this;
  m.angle *= lambda;
  m.offset *= lambda;
  if (lambda == 0.0) m.kind = Kind::Identity;
  return m;
}

}  // namespace vfsd
