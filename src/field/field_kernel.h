#pragma once
/// \file field_kernel.h
/// The velocity of DeformationField evaluated for kLanes path lines at once: segments in
/// structure-of-arrays form with their constants precomputed once per problem, the k = 2 distance and
/// its gradient without a square root per segment (d = (Σ|r_j|⁻²)^(−1/2), ∇d = d³ Σ r_j/|r_j|⁴), a
/// vectorisable sincos for the moving inner polygon, and the closed-form translation/rotation fields.
/// Lanes are independent: a lane's result does not depend on the other lanes, so results do not depend
/// on how path lines are grouped into lanes or threads. Compiled for AVX-512, AVX2 and baseline x86-64
/// with run-time dispatch (no machine-specific build flags).

#include <array>
#include <vector>

#include "field/deformation_field.h"

namespace vfsd {

constexpr int kLanes = 8;

/// kLanes values of one quantity, aligned for vector loads.
struct alignas(64) LaneArray {
  std::array<double, kLanes> v{};
  double& operator[](int i) { return v[i]; }
  double operator[](int i) const { return v[i]; }
};

struct LanePoints {
  LaneArray x, y, z;
};

class FieldKernel {
 public:
  /// \throw InvalidInput when the field is not supported (see supports()).
  explicit FieldKernel(const DeformationField& field);

  /// The kernel covers translation and rotation fields with any k; the quadratic twist uses the scalar
  /// DeformationField path instead.
  static bool supports(const DeformationField& field);

  /// v(p_l, t_l) for every lane l.
  void velocity(const LanePoints& p, const LaneArray& t, LanePoints& v) const;

  /// δ_i(p_l, t_l) and δ_o(p_l) for every lane (the band check at t = 1).
  void deltas(const LanePoints& p, const LaneArray& t, LaneArray& delta_inner, LaneArray& delta_outer) const;

 private:
  struct Segments {
    std::vector<double> px, py, pz, sx, sy, sz, inv_len2, tol2;
    int n = 0;
  };
  static Segments pack(const PolygonDistance& poly);

  Segments inner_, outer_;
  int k_ = 2;
  BlendParams params_;
  bool rotation_ = true;
  double cx_ = 0, cy_ = 0, cz_ = 0;  // field / rotation centre
  double ax_ = 0, ay_ = 0, az_ = 1;  // â (rotation) or d̂ (translation)
  double angle_ = 0;                 // θ (rotation)
  double ox_ = 0, oy_ = 0, oz_ = 0;  // D (translation)
  double magnitude_ = 0;             // θ or L
};

/// sin and cos of kLanes angles (|x| < 1e5; error below 2 ulp of 1), vectorisable. Exposed for tests.
void lane_sincos(const LaneArray& x, LaneArray& s, LaneArray& c);

}  // namespace vfsd
