#pragma once
/// \file rigid_motion.h
/// The handle's rigid motion T_t, t ∈ [0,1] (docs/method.md §4e): rotation R(â, tθ) about centre c, or
/// translation by tD. T_0 is the identity; T_1 is the full motion.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace vfsd {

struct RigidMotion {
  enum class Kind { Identity, Rotation, Translation };
  Kind kind = Kind::Identity;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< rotation centre c (the joint) or translation centre
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< unit rotation axis â
  double angle = 0.0;                                ///< rotation angle θ in radians
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< translation D

  static RigidMotion identity() { return {}; }
  /// Rotation by `angle` radians about the unit `axis` through `centre` (axis is normalised; a zero
  /// angle gives Identity). \throw InvalidInput for a zero or non-finite axis.
  static RigidMotion rotation(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& centre);
  /// Translation by `offset`; `centre` is the inner polygon's barycentre (enters the field only).
  static RigidMotion translation(const Eigen::Vector3d& offset, const Eigen::Vector3d& centre);

  bool is_identity() const { return kind == Kind::Identity; }
  /// R_t (identity for translations).
  Eigen::Matrix3d rotation_at(double t) const;
  /// T_t(x).
  Eigen::Vector3d apply(const Eigen::Vector3d& x, double t = 1.0) const;
  /// T_t⁻¹(x).
  Eigen::Vector3d apply_inverse(const Eigen::Vector3d& x, double t = 1.0) const;
  /// apply(x, t) of the rows `rows` of `from` into the same rows of `to` (which may be `from`), with the
  /// same arithmetic but R_t built once: apply() builds it, with a sine and a cosine, on every call, which
  /// was 2 % of the Table 1 box's deformation (its 27,212 rigid vertices).
  template <class Rows, class Matrix>
  void apply_rows(const Rows& rows, const Matrix& from, Matrix& to, double t = 1.0) const {
    if (kind == Kind::Identity) {
      for (int v : rows) to.row(v) = from.row(v);
    } else if (kind == Kind::Translation) {
      const Eigen::Vector3d d = t * offset;
      for (int v : rows) to.row(v) = (from.row(v).transpose() + d).transpose();
    } else {
      const Eigen::Matrix3d R = rotation_at(t);
      for (int v : rows) to.row(v) = (R * (from.row(v).transpose() - centre) + centre).transpose();
    }
  }
  /// The motion scaled by λ (angle λθ or offset λD): T^λ_1 = T_λ.
  RigidMotion scaled(double lambda) const;
};

}  // namespace vfsd
