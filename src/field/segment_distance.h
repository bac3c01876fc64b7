#pragma once
/// \file segment_distance.h
/// Euclidean distance to a line segment with its gradient and Hessian (docs/method.md §4a).

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products

namespace vfsd {

/// A distance-like scalar with first and (optionally) second derivatives.
struct DistanceValue {
  double value = 0.0;                                    ///< the distance
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();    ///< ∇ of the distance (0 on the curve)
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();     ///< Hessian (only if requested; 0 on the curve)
  bool on_curve = false;  ///< the query lies on the segment/polygon: value 0, derivatives undefined (set to 0)
};

/// A segment P→Q with the constants one distance query needs, computed once.
struct Segment {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();      ///< start point P
  Eigen::Vector3d s = Eigen::Vector3d::Zero();      ///< Q − P
  Eigen::Vector3d s_hat = Eigen::Vector3d::Zero();  ///< s/|s| (0 when degenerate)
  double inv_len2 = 0.0;                            ///< 1/|s|² (0 when degenerate)
  bool degenerate = true;                           ///< |s| below 1e-12 × max(1, |P|): treated as the point P
  /// Distances at or below this are rounding noise of a point on the segment (16ε(|P|+|Q|)): on the curve.
  double on_curve_tol = 0.0;
};

/// Builds the segment P→Q.
Segment make_segment(const Eigen::Vector3d& P, const Eigen::Vector3d& Q);

/// Vector from the closest point of the segment to x (r = x − X*), computed directly, never through
/// √(|x−P|²−proj²). \param[out] interior true when the closest point is strictly inside the segment.
inline Eigen::Vector3d segment_offset(const Segment& seg, const Eigen::Vector3d& x, bool* interior = nullptr) {
  const Eigen::Vector3d xp = x - seg.p;
  if (seg.degenerate) {
    if (interior) *interior = false;
    return xp;
  }
  double tau = xp.dot(seg.s) * seg.inv_len2;
  bool inside = true;
  if (tau <= 0.0) { tau = 0.0; inside = false; }
  else if (tau >= 1.0) { tau = 1.0; inside = false; }
  if (interior) *interior = inside;
  return xp - tau * seg.s;
}

/// Distance l(x) to the segment, ∇l = (x − X*)/l and, if `with_hessian`,
/// H_l = (I − ŝŝᵀ − nnᵀ)/l inside the segment's slab and (I − nnᵀ)/l in the end-cap zones.
/// For l ≤ max(seg.on_curve_tol, 1e-300) the point is on the segment (a point computed on it in floating
/// point lies ~ε|x| off it, with a meaningless direction r/l): value 0, zero derivatives, on_curve = true.
DistanceValue segment_distance(const Segment& seg, const Eigen::Vector3d& x, bool with_hessian);

}  // namespace vfsd
