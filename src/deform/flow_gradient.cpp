#include "deform/flow_gradient.h"

namespace vfsd {

namespace {
/// Position and the scaled flow gradient L·F (column-major), one integrator state.
using FlowState = Eigen::Matrix<double, 12, 1>;
}  // namespace

Eigen::Vector3d integrate_flow_gradient(const DeformationField& field, const IntegratorSettings& is,
                                        const Eigen::Vector3d& x0, double length, Eigen::Matrix3d& F,
                                        PathStats* stats) {
  const auto rhs = [&field](const FlowState& y, double t) {
    const Eigen::Vector3d x = y.head<3>();
    const Eigen::Matrix3d J = field.jacobian(x, t);
    FlowState dy;
    dy.head<3>() = field.velocity(x, t);
    Eigen::Map<Eigen::Matrix3d>(dy.data() + 3) = J * Eigen::Map<const Eigen::Matrix3d>(y.data() + 3);
    return dy;
  };
  FlowState y0;
  y0.head<3>() = x0;
  Eigen::Map<Eigen::Matrix3d>(y0.data() + 3) = length * Eigen::Matrix3d::Identity();
  const FlowState y = is.method == Integrator::Rk4 ? integrate_rk4_state(rhs, y0, 0.0, 1.0, is.rk4_steps, stats)
                                                   : integrate_dopri5_state(rhs, y0, 0.0, 1.0, is, stats);
  F = Eigen::Map<const Eigen::Matrix3d>(y.data() + 3) / length;
  return y.head<3>();
}

}  // namespace vfsd
