#include "field/segment_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vfsd {

Segment make_segment(const Eigen::Vector3d& P, const Eigen::Vector3d& Q) {
  Segment seg;
  seg.p = P;
  seg.s = Q - P;
  const double len2 = seg.s.squaredNorm();
  const double scale = std::max(1.0, P.norm());
  seg.degenerate = !(len2 > 1e-24 * scale * scale);
  seg.on_curve_tol = 16.0 * std::numeric_limits<double>::epsilon() * (P.norm() + Q.norm());
  if (!seg.degenerate) {
    seg.inv_len2 = 1.0 / len2;
    seg.s_hat = seg.s / std::sqrt(len2);
  }
  return seg;
}

DistanceValue segment_distance(const Segment& seg, const Eigen::Vector3d& x, bool with_hessian) {
  DistanceValue out;
  bool interior = false;
  const Eigen::Vector3d r = segment_offset(seg, x, &interior);
  const double l = r.norm();
  if (!(l > std::max(seg.on_curve_tol, 1e-300))) {
    out.on_curve = true;
    return out;
  }
  out.value = l;
  const Eigen::Vector3d n = r / l;
  out.gradient = n;
  if (with_hessian) {
    Eigen::Matrix3d H = Eigen::Matrix3d::Identity() - n * n.transpose();
    if (interior) H -= seg.s_hat * seg.s_hat.transpose();
    out.hessian = H / l;
  }
  return out;
}

}  // namespace vfsd
