#include "deform/problem_field.h"

namespace vfsd {

DeformationField make_vfsd_field(const Problem& problem, double amount) {
  const RigidMotion motion = problem.motion.scaled(amount);
  MotionField mf = MotionField::from_motion(motion);
  if (problem.quadratic_twist) {
    const double s_h = motion.axis.dot(problem.boundaries.inner.barycenter() - motion.centre);
    mf = MotionField::quadratic_twist(motion, s_h);
  }
  return DeformationField(problem.boundaries.inner, problem.boundaries.outer, problem.boundaries.params, motion, mf);
}

}  // namespace vfsd
