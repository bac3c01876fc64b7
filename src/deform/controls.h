#pragma once
/// \file controls.h
/// Knob and joint controls (paper Sec. 4, docs/method.md §4g): turn a dragged knob, an axis and angle, an
/// offset or a twist angle into the handle's rigid motion.

#include <Eigen/Core>

#include "field/rigid_motion.h"

namespace vfsd {

/// Rotation about the joint j that carries the knob k₀ towards k₁: r₀ = k₀ − j, r₁ = |r₀|(k₁−j)/|k₁−j|,
/// â = r₀×r₁/|r₀×r₁|, θ = atan2(|r₀×r₁|, r₀·r₁) ∈ [0, π]. Identity when r₁ ∥ r₀ (|r₀×r₁| < 1e-12|r₀|²).
/// \throw InvalidInput when the knob or k₁ coincides with the joint, or k₁ is opposite k₀ (θ = π,
///        the axis is ambiguous).
RigidMotion rotation_from_knob(const Eigen::Vector3d& knob, const Eigen::Vector3d& knob_to,
                               const Eigen::Vector3d& joint);

/// Translation D = k₁ − k₀ about the inner polygon's rest barycentre `centre`.
RigidMotion translation_from_knob(const Eigen::Vector3d& knob, const Eigen::Vector3d& knob_to,
                                  const Eigen::Vector3d& centre);

/// Twist by `angle` radians about the axis joint→knob through the joint.
/// \throw InvalidInput when the knob coincides with the joint.
RigidMotion twist_from_knob(const Eigen::Vector3d& knob, const Eigen::Vector3d& joint, double angle);

}  // namespace vfsd
