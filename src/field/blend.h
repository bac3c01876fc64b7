#pragma once
/// \file blend.h
/// The blending function of Eq. 7 in closed form (docs/method.md §4c):
///   b = ω_i δ_o³ / (ω_i δ_o³ + ω_o δ_i³) = 1/(1+ρ),  ρ = (ω_o/ω_i)(δ_i/δ_o)³,
/// with δ_i = d_i − t_i and δ_o = d_o − t_o, clamped to b = 1 inside the inner tube (δ_i ≤ 0, checked
/// first) and b = 0 inside the outer tube (δ_o ≤ 0). b has two vanishing derivatives at both tubes.

#include <Eigen/Core>

#include "field/segment_distance.h"

namespace vfsd {

/// Thresholds and user weights of the two boundaries.
struct BlendParams {
  double t_inner = 0.1;   ///< inner tube threshold t_i (> 0)
  double t_outer = 0.1;   ///< outer tube threshold t_o (> 0)
  double w_inner = 1.0;   ///< user weight ω_i (> 0); larger keeps b near 1 longer
  double w_outer = 1.0;   ///< user weight ω_o (> 0)
};

enum class BlendZone { InnerTube, OuterTube, Between };

struct BlendValue {
  double b = 0.0;                                     ///< blend in [0,1]
  double beta = 0.0;                                  ///< b(1−b), computed as ρ/(1+ρ)² (never b − b²)
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero(); ///< ∇b = 3β(∇d_o/δ_o − ∇d_i/δ_i)
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();  ///< H_b = β[(1−2b)∇g∇gᵀ − H_g] (if requested)
  BlendZone zone = BlendZone::Between;
};

/// Evaluates b from the two distance values. Quotients β/δ are formed in the overflow-free way
/// of docs/method.md §4c, so the result is finite for every δ_i, δ_o > 0 that are not both tiny.
/// \param with_hessian requires the Hessians in `inner` and `outer`.
BlendValue blend(const DistanceValue& inner, const DistanceValue& outer, const BlendParams& params,
                 bool with_hessian);

/// The value b only, from δ_i and δ_o (same clamping).
double blend_value(double delta_inner, double delta_outer, const BlendParams& params);

}  // namespace vfsd
