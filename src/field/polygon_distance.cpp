#include "field/polygon_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

namespace vfsd {

PolygonDistance::PolygonDistance(std::vector<Eigen::Vector3d> points, int k)
    : points_(std::move(points)), k_(k) {
  VFSD_CHECK(points_.size() >= 3, "polygon: ", points_.size(), " points, need at least 3");
  VFSD_CHECK(k_ >= 1, "polygon distance: k must be >= 1, got ", k_);
  for (size_t j = 0; j < points_.size(); ++j)
    VFSD_CHECK(points_[j].allFinite(), "polygon: point ", j, " is not finite");
  segments_.reserve(points_.size());
  for (size_t j = 0; j < points_.size(); ++j)
    segments_.push_back(make_segment(points_[j], points_[(j + 1) % points_.size()]));
}

Eigen::Vector3d PolygonDistance::barycenter() const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points_) c += p;
  return c / static_cast<double>(points_.size());
}

double PolygonDistance::true_distance(const Eigen::Vector3d& x) const {
  double m2 = std::numeric_limits<double>::infinity();
  for (const auto& seg : segments_) m2 = std::min(m2, segment_offset(seg, x).squaredNorm());
  return std::sqrt(m2);
}

namespace {
// (m/l)^k for the generic exponent; the common k = 2 needs no pow.
inline double ratio_pow(double ratio, int k) {
  switch (k) {
    case 1: return ratio;
    case 2: return ratio * ratio;
    case 3: return ratio * ratio * ratio;
    default: return std::pow(ratio, k);
  }
}
}  // namespace

double PolygonDistance::value(const Eigen::Vector3d& x) const {
  // Stable evaluation d = m (Σ (m/l_j)^k)^(−1/k), m = min l_j, so nothing over- or underflows.
  const size_t n = segments_.size();
  double l[64];
  std::vector<double> heap;
  double* ls = l;
  if (n > 64) { heap.resize(n); ls = heap.data(); }
  double m = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < n; ++j) {
    ls[j] = segment_offset(segments_[j], x).norm();
    if (!(ls[j] > std::max(segments_[j].on_curve_tol, 1e-300))) return 0.0;  // on the curve, as evaluate()
    m = std::min(m, ls[j]);
  }
  if (!(m > 1e-300)) return 0.0;
  double sum = 0.0;
  for (size_t j = 0; j < n; ++j) sum += ratio_pow(m / ls[j], k_);
  return k_ == 2 ? m / std::sqrt(sum) : m * std::pow(sum, -1.0 / k_);
}

DistanceValue PolygonDistance::evaluate(const Eigen::Vector3d& x, bool with_hessian) const {
  if (with_hessian) return evaluate_with_hessian(x);
  // Value and gradient only: offsets r_j and lengths l_j, nothing else (the hot path of the scalar field).
  const size_t n = segments_.size();
  double l_small[64];
  Eigen::Vector3d r_small[64];
  std::vector<double> l_heap;
  std::vector<Eigen::Vector3d> r_heap;
  double* ls = l_small;
  Eigen::Vector3d* rs = r_small;
  if (n > 64) {
    l_heap.resize(n);
    r_heap.resize(n);
    ls = l_heap.data();
    rs = r_heap.data();
  }
  double m = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < n; ++j) {
    rs[j] = segment_offset(segments_[j], x);
    ls[j] = rs[j].norm();
    if (!(ls[j] > std::max(segments_[j].on_curve_tol, 1e-300))) {
      DistanceValue out;
      out.on_curve = true;
      return out;
    }
    m = std::min(m, ls[j]);
  }
  double sum = 0.0;
  for (size_t j = 0; j < n; ++j) sum += ratio_pow(m / ls[j], k_);
  DistanceValue out;
  out.value = k_ == 2 ? m / std::sqrt(sum) : m * std::pow(sum, -1.0 / k_);
  const double d = out.value;
  for (size_t j = 0; j < n; ++j) {
    // (d/l_j)^(k+1) ∇l_j with ∇l_j = r_j/l_j, rounded exactly as in evaluate_with_hessian().
    const double w = ratio_pow(d / ls[j], k_) * (d / ls[j]);
    out.gradient += w * (rs[j] / ls[j]);
  }
  return out;
}

DistanceValue PolygonDistance::evaluate_with_hessian(const Eigen::Vector3d& x) const {
  const size_t n = segments_.size();
  std::vector<DistanceValue> parts(n);
  double m = std::numeric_limits<double>::infinity();
  for (size_t j = 0; j < n; ++j) {
    parts[j] = segment_distance(segments_[j], x, true);
    if (parts[j].on_curve) {
      DistanceValue out;
      out.on_curve = true;
      return out;
    }
    m = std::min(m, parts[j].value);
  }
  double sum = 0.0;
  for (size_t j = 0; j < n; ++j) sum += ratio_pow(m / parts[j].value, k_);
  DistanceValue out;
  out.value = k_ == 2 ? m / std::sqrt(sum) : m * std::pow(sum, -1.0 / k_);
  const double d = out.value;
  for (size_t j = 0; j < n; ++j) {
    const double w = ratio_pow(d / parts[j].value, k_) * (d / parts[j].value);  // (d/l_j)^(k+1)
    out.gradient += w * parts[j].gradient;
    out.hessian += w * (parts[j].hessian -
                        (k_ + 1) * parts[j].gradient * parts[j].gradient.transpose() / parts[j].value);
  }
  out.hessian += (k_ + 1) * out.gradient * out.gradient.transpose() / d;
  return out;
}

}  // namespace vfsd
