#pragma once
/// \file polygon_distance.h
/// The smooth approximate distance to a closed polygon, Eq. 6 of the paper (docs/method.md §4b):
///   d(x) = (Σ_j l_j(x)^(−k))^(−1/k),  l_j the distance to segment j.
/// It underestimates: min_j l_j · n^(−1/k) ≤ d ≤ min_j l_j.

#include <Eigen/Core>
#include <vector>

#include "field/segment_distance.h"

namespace vfsd {

class PolygonDistance {
 public:
  PolygonDistance() = default;
  /// \param points closed polygon (the last point joins the first), at least 3 points.
  /// \param k exponent of Eq. 6, k ≥ 1 (the paper uses 2).
  /// \throw InvalidInput for fewer than 3 points, k < 1 or non-finite coordinates.
  PolygonDistance(std::vector<Eigen::Vector3d> points, int k);

  /// d(x) only.
  double value(const Eigen::Vector3d& x) const;
  /// d, ∇d = Σ w_j ∇l_j with w_j = (d/l_j)^(k+1), and optionally
  /// H_d = Σ w_j [H_lj − (k+1)∇l_j∇l_jᵀ/l_j] + (k+1)∇d∇dᵀ/d.
  /// On the polygon (some l_j = 0): d = 0 with zero derivatives and on_curve = true.
  DistanceValue evaluate(const Eigen::Vector3d& x, bool with_hessian) const;
  /// The true Euclidean distance min_j l_j to the polygon.
  double true_distance(const Eigen::Vector3d& x) const;

  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const std::vector<Segment>& segments() const { return segments_; }
  int k() const { return k_; }
  /// Mean of the polygon points (the translation centre of the paper).
  Eigen::Vector3d barycenter() const;

 private:
  DistanceValue evaluate_with_hessian(const Eigen::Vector3d& x) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<Segment> segments_;
  int k_ = 2;
};

}  // namespace vfsd
