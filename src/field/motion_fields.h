#pragma once
/// \file motion_fields.h
/// The simple scalar-field pairs (e, f) whose v = ∇e×∇f is a translation, rotation or twist
/// (Eq. 2, Eq. 3 and the quadratic twist of docs/method.md §4d), with the speed normalisation that makes
/// integration over t ∈ [0,1] reach exactly the motion's angle or offset where b ≡ 1.

#include <Eigen/Core>

#include "field/rigid_motion.h"

namespace vfsd {

enum class FieldKind {
  Translation,     ///< e = L û·y, f = ŵ·y: ∇e×∇f = D
  Rotation,        ///< e = (θ/2) â·y, f = |â×y|²: ∇e×∇f = θ â×y
  QuadraticTwist,  ///< e = β s², f = |y⊥|², β = Θ/(4 s_h): ∇e×∇f = 4βs â×y
};

/// The parameters of one field pair; y = x − centre.
struct MotionField {
  FieldKind kind = FieldKind::Rotation;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< d̂ (translation) or â (rotation, twist)
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();          ///< translation: û ⟂ d̂
  Eigen::Vector3d w = Eigen::Vector3d::UnitY();          ///< translation: ŵ = d̂ × û
  double magnitude = 0.0;  ///< L = |D| (translation), θ (rotation), β (twist)

  /// The field of a rotation or translation motion. \pre !motion.is_identity()
  static MotionField from_motion(const RigidMotion& motion);
  /// The quadratic twist of angle Θ about the motion's axis through its centre, normalised so the
  /// axial coordinate `s_h` (of the inner polygon's barycentre) turns by exactly Θ.
  static MotionField quadratic_twist(const RigidMotion& rotation, double s_h);
  /// Same translation field with another choice of û about d̂ (for the independence test).
  MotionField with_u(const Eigen::Vector3d& u_new) const;
};

/// e, f and their gradients and Hessians at x.
struct ScalarPair {
  double e = 0.0, f = 0.0;
  Eigen::Vector3d grad_e = Eigen::Vector3d::Zero(), grad_f = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hess_e = Eigen::Matrix3d::Zero(), hess_f = Eigen::Matrix3d::Zero();
};

ScalarPair evaluate_scalar_pair(const MotionField& field, const Eigen::Vector3d& x);

}  // namespace vfsd
