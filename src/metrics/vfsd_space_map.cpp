#include "metrics/vfsd_space_map.h"

#include <cmath>
#include <memory>

#include "core/errors.h"
#include "deform/integrator.h"
#include "deform/problem_field.h"
#include "field/deformation_field.h"

namespace vfsd {

namespace {
/// Position and the scaled flow gradient L·F (column-major), one DOPRI5 state: scaling F by the
/// length L makes every component a length, so one absolute tolerance holds both.
using FlowState = Eigen::Matrix<double, 12, 1>;
}  // namespace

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
  // The variational equation dF/dt = J_v(x(t), t) F, F(0) = I, along the path line: F(1) = ∂φ/∂X.
  // tr J_v = 0 exactly (docs/method.md §4d), so det F = 1 up to the integrator (Liouville).
  SpaceMap::MapWithJacobian with_jacobian = [field, is, length](const Eigen::Vector3d& x0,
                                                                 Eigen::Matrix3d& F) -> Eigen::Vector3d {
    const auto rhs = [&field](const FlowState& y, double t) {
      const Eigen::Vector3d x = y.head<3>();
      const Eigen::Matrix3d J = field->jacobian(x, t);
      FlowState dy;
      dy.head<3>() = field->velocity(x, t);
      Eigen::Map<Eigen::Matrix3d>(dy.data() + 3) = J * Eigen::Map<const Eigen::Matrix3d>(y.data() + 3);
      return dy;
    };
    FlowState y0;
    y0.head<3>() = x0;
    Eigen::Map<Eigen::Matrix3d>(y0.data() + 3) = length * Eigen::Matrix3d::Identity();
    const FlowState y = is.method == Integrator::Rk4 ? integrate_rk4_state(rhs, y0, 0.0, 1.0, is.rk4_steps)
                                                     : integrate_dopri5_state(rhs, y0, 0.0, 1.0, is);
    F = Eigen::Map<const Eigen::Matrix3d>(y.data() + 3) / length;
    return y.head<3>();
  };
  return SpaceMap(std::move(map), std::move(with_jacobian));
}

}  // namespace vfsd
