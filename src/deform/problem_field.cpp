#include "deform/problem_field.h"

#include "core/errors.h"

namespace vfsd {

MotionField make_motion_field(const Problem& problem, const RigidMotion& motion) {
  if (!problem.quadratic_twist) return MotionField::from_motion(motion);
  const double s_h = motion.axis.dot(problem.boundaries.inner.barycenter() - motion.centre);
  return MotionField::quadratic_twist(motion, s_h);
}

DeformationField make_vfsd_field(const Problem& problem, const RigidMotion& motion) {
  // One field cannot move a problem with a central boundary: its two stages do (docs/method.md §4j).
  VFSD_CHECK(problem.central == nullptr, problem.name, ": the central boundary is supported by the vfsd method's "
             "deformation and reference error only, not by this computation (docs/method.md §4j)");
  const Boundaries& b = problem.boundaries;
  return DeformationField(b.inner, b.outer, b.params, motion, make_motion_field(problem, motion));
}

DeformationField make_vfsd_field(const Problem& problem, double amount) {
  return make_vfsd_field(problem, problem.motion.scaled(amount));
}

}  // namespace vfsd
