#pragma once
/// \file blended_velocity.h
/// The divergence-free field v = ∇(b e) × ∇(b f) (Eq. 1, 4, 5) in its expanded form
///   v = b² (∇e×∇f) + b ∇b × (e∇f − f∇e)
/// and its analytic Jacobian J_v = [∇p]× H_q − [∇q]× H_p (trace 0 exactly).

#include <Eigen/Core>

#include "field/blend.h"
#include "field/motion_fields.h"

namespace vfsd {

/// The expanded form of v from the pair (e, f) and the blend b.
Eigen::Vector3d blended_velocity(const ScalarPair& ef, const BlendValue& b);

/// v = ∇p × ∇q computed literally with ∇p = b∇e + e∇b, ∇q = b∇f + f∇b (the test oracle).
Eigen::Vector3d brute_force_velocity(const ScalarPair& ef, const BlendValue& b);

/// J_v with H_p = b H_e + ∇b∇eᵀ + ∇e∇bᵀ + e H_b (same for q). \pre b.hessian was computed.
Eigen::Matrix3d blended_jacobian(const ScalarPair& ef, const BlendValue& b);

/// Closed form for translation: v = L[ b² d̂ + b ∇b × (d̂ × y) ] (independent of û, ŵ).
Eigen::Vector3d translation_velocity(const MotionField& field, const Eigen::Vector3d& x, double b,
                                     const Eigen::Vector3d& grad_b);

/// Closed form for rotation: v = θ[ b² (â×y) + ½ b ∇b × (2 s y⊥ − |y⊥|² â) ].
Eigen::Vector3d rotation_velocity(const MotionField& field, const Eigen::Vector3d& x, double b,
                                  const Eigen::Vector3d& grad_b);

}  // namespace vfsd
