#pragma once
/// \file flow_gradient.h
/// The deformation gradient of the VFSD flow at one point: the path line and the variational equation
/// dF/dt = J_v(x(t), t) F, F(0) = I, integrated in one state (position and L·F, so one absolute tolerance
/// in mesh units holds both), F(1) = ∂φ/∂X. tr J_v = 0 (docs/method.md §4d), so det F = 1 up to the
/// integrator. Shared by the space map of the field distortion (metrics/vfsd_space_map.h) and the
/// Jacobian normals (deform/jacobian_normals.h).

#include <Eigen/Core>

#include "deform/integrator.h"
#include "field/deformation_field.h"

namespace vfsd {

/// φ(x0) (returned) and F = ∂φ/∂X at x0 for the flow of `field` from t = 0 to 1.
/// \param length the scale L of F in the state (the bbox diagonal; > 0).
/// \throw IntegrationFailure where the path line cannot be integrated.
Eigen::Vector3d integrate_flow_gradient(const DeformationField& field, const IntegratorSettings& settings,
                                        const Eigen::Vector3d& x0, double length, Eigen::Matrix3d& F,
                                        PathStats* stats = nullptr);

}  // namespace vfsd
