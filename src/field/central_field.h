#pragma once
/// \file central_field.h
/// The two-stage field of a central boundary (docs/method.md §4j) in world coordinates. Stage A blends the
/// inner tube (moving with T_t) against the central tube, stage B the central tube (moving with the
/// central motion C_t = T_{αt}) against the fixed outer tube. On the inner side of the central tube
///   u_A(x, t) = ω_C(x) + R_C(t) v_A(C_t⁻¹ x, t)      (ω_C: the rigid velocity field of C)
/// with v_A the paper's field of the relative motion A_t = C_t⁻¹ T_t = T_{(1−α)t} between the inner polygon
/// and the central polygon at rest; on the outer side u_B(x, t) = v_B(x, t), the paper's field with the
/// central polygon as its inner one. Both are sums of fields ∇p × ∇q, divergence-free, and both equal
/// ω_C inside the central tube with their first derivatives continuous across its surface (§4j proofs).
/// Pure functions of (x, t); safe to call from many threads.

#include <Eigen/Core>

#include "field/deformation_field.h"
#include "field/rigid_motion.h"

namespace vfsd {

/// Which stage's formula a point follows: the side of the central tube its path line starts on (the tube's
/// surface is material, so a path line never changes side, §4j).
enum class CentralSide { Inner, Outer };

class CentralField {
 public:
  /// \param stage_a the paper's field for inner → central polygon (central at rest) under A = T_{1−α}.
  /// \param stage_b the paper's field for central → outer polygon under C = T_α.
  /// \param central C, the central polygon's motion (not the identity).
  CentralField(DeformationField stage_a, DeformationField stage_b, RigidMotion central);

  /// u(x, t) on `side`.
  Eigen::Vector3d velocity(const Eigen::Vector3d& x, double t, CentralSide side) const;
  /// J_u(x, t) on `side` (analytic: J_ωC + R_C J_A R_Cᵀ, or J_B).
  Eigen::Matrix3d jacobian(const Eigen::Vector3d& x, double t, CentralSide side) const;
  /// The rigid velocity ω_C(x) of the central motion (the field inside the central tube).
  Eigen::Vector3d central_velocity(const Eigen::Vector3d& x) const;
  /// δ_c(x, t) = d_c⁰(C_t⁻¹ x) − t_c: the signed offset from the moving central tube (≤ 0 inside).
  double central_delta(const Eigen::Vector3d& x, double t) const;

  const DeformationField& stage_a() const { return a_; }
  const DeformationField& stage_b() const { return b_; }
  const RigidMotion& central_motion() const { return c_; }

 private:
  DeformationField a_;
  DeformationField b_;
  RigidMotion c_;
  Eigen::Vector3d omega_ = Eigen::Vector3d::Zero();  ///< θ_C â for a rotation, 0 for a translation
};

}  // namespace vfsd
