#pragma once
/// \file singular_values.h
/// The conformal ratio σmax/σmin with its cap, shared by the surface (per triangle, 3×2 F) and the
/// field (per voxel, 3×3 F) distortion so both report the same figure for a collapsed element.

#include <Eigen/Core>
#include <algorithm>

namespace vfsd {

/// σmax/σmin of a collapsed element (σmin ≤ σmax / kConformalCap, or σmin = 0) is reported as this
/// value instead of infinity: finite in JSON, and far above any ratio a valid deformation reaches.
inline constexpr double kConformalCap = 1e12;

/// True when σmin is zero or below σmax / kConformalCap (the element collapsed to lower dimension).
inline bool is_collapsed(double sigma_max, double sigma_min) {
  return sigma_min <= 0.0 || sigma_min * kConformalCap <= sigma_max;
}

/// σmax/σmin, kConformalCap for a collapsed element. \pre σmax ≥ σmin ≥ 0.
inline double conformal_ratio(double sigma_max, double sigma_min) {
  return is_collapsed(sigma_max, sigma_min) ? kConformalCap : std::min(kConformalCap, sigma_max / sigma_min);
}

/// Singular values σ₁ ≥ σ₂ ≥ σ₃ of a 3×3 matrix (Jacobi SVD: accurate for the small ones too).
Eigen::Vector3d singular_values(const Eigen::Matrix3d& F);

}  // namespace vfsd
