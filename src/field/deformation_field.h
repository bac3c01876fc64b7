#pragma once
/// \file deformation_field.h
/// The time-dependent field of the implicit-boundary method (docs/method.md §4e): the inner polygon moves with
/// the handle, d_i(x,t) = d_i⁰(T_t⁻¹ x); the outer polygon, the centre and e, f stay fixed, so only
/// b changes over time. Pure functions of (x, t); safe to call from many threads.

#include <Eigen/Core>

#include "field/blend.h"
#include "field/motion_fields.h"
#include "field/polygon_distance.h"
#include "field/rigid_motion.h"

namespace vfsd {

/// Everything one field evaluation needs.
struct FieldState {
  double delta_inner = 0.0;  ///< δ_i(x,t) = d_i − t_i
  double delta_outer = 0.0;  ///< δ_o(x) = d_o − t_o
  BlendValue blend;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

class DeformationField {
 public:
  /// \param motion the handle's rigid motion T_t (not identity).
  /// \param field the scalar pair: MotionField::from_motion(motion) or a quadratic twist.
  DeformationField(PolygonDistance inner, PolygonDistance outer, BlendParams params, RigidMotion motion,
                   MotionField field);

  /// v(x, t).
  Eigen::Vector3d velocity(const Eigen::Vector3d& x, double t) const;
  /// v, b and the deltas at (x, t).
  FieldState evaluate(const Eigen::Vector3d& x, double t) const;
  /// J_v(x, t) (analytic; needs Hessians, 2–3× the cost of v).
  Eigen::Matrix3d jacobian(const Eigen::Vector3d& x, double t) const;
  /// The inner distance at time t with derivatives: d_i⁰(T_t⁻¹x), R_t∇d_i⁰, R_t H⁰ R_tᵀ.
  DistanceValue inner_distance(const Eigen::Vector3d& x, double t, bool with_hessian) const;
  /// The blend with derivatives at (x, t).
  BlendValue blend(const Eigen::Vector3d& x, double t, bool with_hessian) const;

  const PolygonDistance& inner() const { return inner_; }
  const PolygonDistance& outer() const { return outer_; }
  const BlendParams& params() const { return params_; }
  const RigidMotion& motion() const { return motion_; }
  const MotionField& field() const { return field_; }

 private:
  PolygonDistance inner_, outer_;
  BlendParams params_;
  RigidMotion motion_;
  MotionField field_;
};

}  // namespace vfsd
