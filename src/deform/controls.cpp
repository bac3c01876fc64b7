#include "deform/controls.h"

#include <cmath>

#include "core/errors.h"

namespace vfsd {

RigidMotion rotation_from_knob(const Eigen::Vector3d& knob, const Eigen::Vector3d& knob_to,
                               const Eigen::Vector3d& joint) {
  const Eigen::Vector3d r0 = knob - joint;
  const Eigen::Vector3d d1 = knob_to - joint;
  const double n0 = r0.norm(), n1 = d1.norm();
  VFSD_CHECK(n0 > 1e-12 * std::max(1.0, joint.norm()), "rotate: the knob coincides with the joint");
  VFSD_CHECK(n1 > 1e-12 * std::max(1.0, joint.norm()), "rotate: knob_to coincides with the joint");
  const Eigen::Vector3d r1 = (n0 / n1) * d1;
  const Eigen::Vector3d cr = r0.cross(r1);
  const double sin_part = cr.norm(), cos_part = r0.dot(r1);
  if (sin_part < 1e-12 * n0 * n0) {
    VFSD_CHECK(cos_part > 0, "rotate: knob_to is opposite the knob across the joint (180 degrees): the ",
               "rotation axis is ambiguous; give \"axis\" and \"angle_deg\" instead");
    return RigidMotion::identity();
  }
  return RigidMotion::rotation(cr / sin_part, std::atan2(sin_part, cos_part), joint);
}

RigidMotion translation_from_knob(const Eigen::Vector3d& knob, const Eigen::Vector3d& knob_to,
                                  const Eigen::Vector3d& centre) {
  return RigidMotion::translation(knob_to - knob, centre);
}

RigidMotion twist_from_knob(const Eigen::Vector3d& knob, const Eigen::Vector3d& joint, double angle) {
  const Eigen::Vector3d axis = knob - joint;
  VFSD_CHECK(axis.norm() > 1e-12 * std::max(1.0, joint.norm()),
             "twist: the knob coincides with the joint, so the twist axis joint->knob is undefined");
  return RigidMotion::rotation(axis, angle, joint);
}

}  // namespace vfsd
