#include "metrics/vfsd_space_map.h"

#include <cmath>
#include <memory>

#include "core/errors.h"
#include "deform/flow_gradient.h"
#include "deform/integrator.h"
#include "deform/problem_field.h"
#include "field/deformation_field.h"

namespace vfsd {

SpaceMap make_vfsd_space_map(const Problem& problem, double amount) {
  VFSD_CHECK(std::isfinite(amount), "make_vfsd_space_map: amount must be finite, got ", amount);
  const RigidMotion motion = problem.motion.scaled(amount);
  if (motion.is_identity())
    return SpaceMap([](const Eigen::Vector3d& x) { return x; },
                    [](const Eigen::Vector3d& x, Eigen::Matrix3d& F) {
                      F.setIdentity();
                      return x;
                    });
  auto field = std::make_shared<const DeformationField>(make_vfsd_field(problem, amount));
  const IntegratorSettings is = problem.integration;
  const Eigen::Vector3d extent = problem.rest.V.colwise().maxCoeff() - problem.rest.V.colwise().minCoeff();
  const double length = extent.norm() > 0.0 ? extent.norm() : 1.0;

  SpaceMap::Map map = [field, is](const Eigen::Vector3d& x0) -> Eigen::Vector3d {
    const auto velocity = [&field](const Eigen::Vector3d& x, double t) { return field->velocity(x, t); };
    return is.method == Integrator::Rk4 ? integrate_rk4(velocity, x0, 0.0, 1.0, is.rk4_steps)
                                        : integrate_dopri5(velocity, x0, 0.0, 1.0, is);
  };
  // The variational equation dF/dt = J_v(x(t), t) F, F(0) = I, along the path line: F(1) = ∂φ/∂X
  // (deform/flow_gradient.h; det F = 1 up to the integrator, Liouville).
  SpaceMap::MapWithJacobian with_jacobian = [field, is, length](const Eigen::Vector3d& x0,
                                                                 Eigen::Matrix3d& F) -> Eigen::Vector3d {
    return integrate_flow_gradient(*field, is, x0, length, F);
  };
  return SpaceMap(std::move(map), std::move(with_jacobian));
}

}  // namespace vfsd
