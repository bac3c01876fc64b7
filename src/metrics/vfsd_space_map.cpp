#include "metrics/vfsd_space_map.h"

#include <cmath>
#include <memory>

#include "core/errors.h"
#include "deform/integrator.h"
#include "field/deformation_field.h"

namespace vfsd {

SpaceMap make_vfsd_space_map(const Problem& problem, double amount) {
  VFSD_CHECK(std::isfinite(amount), "make_vfsd_space_map: amount must be finite, got ", amount);
  const RigidMotion motion = problem.motion.scaled(amount);
  if (motion.is_identity()) return [](const Eigen::Vector3d& x) { return x; };
  // Same field construction as VfsdDeformer::deform.
  MotionField mf = MotionField::from_motion(motion);
  if (problem.quadratic_twist) {
    const double s_h = motion.axis.dot(problem.boundaries.inner.barycenter() - motion.centre);
    mf = MotionField::quadratic_twist(motion, s_h);
  }
  auto field = std::make_shared<const DeformationField>(problem.boundaries.inner, problem.boundaries.outer,
                                                        problem.boundaries.params, motion, mf);
  const IntegratorSettings is = problem.integration;
  return [field, is](const Eigen::Vector3d& x0) -> Eigen::Vector3d {
    const auto velocity = [&field](const Eigen::Vector3d& x, double t) { return field->velocity(x, t); };
    return is.method == Integrator::Rk4 ? integrate_rk4(velocity, x0, 0.0, 1.0, is.rk4_steps)
                                        : integrate_dopri5(velocity, x0, 0.0, 1.0, is);
  };
}

}  // namespace vfsd
