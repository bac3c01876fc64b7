#include "deform/preflight.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"

namespace vfsd {

namespace {

// Two unit vectors spanning the plane perpendicular to d.
void perpendicular_basis(const Eigen::Vector3d& d, Eigen::Vector3d& a, Eigen::Vector3d& b) {
  const Eigen::Vector3d helper = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  a = (helper - helper.dot(d) * d).normalized();
  b = d.cross(a);
}

// True distance to the polygon of the last point along the ray from `origin` in direction `dir`
// (up to `reach`) at which d ≤ t. (The ray length itself overstates the tube where the ray runs
// close to a neighbouring segment.)
double ray_extent(const PolygonDistance& poly, double t, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& dir, double reach) {
  const int steps = 48;
  double last_inside = 0.0;
  for (int i = 1; i <= steps; ++i) {
    const double r = reach * i / steps;
    if (poly.value(origin + r * dir) <= t) last_inside = r;
  }
  double lo = last_inside, hi = std::min(reach, last_inside + reach / steps);
  for (int it = 0; it < 30 && hi - lo > 1e-6 * reach; ++it) {
    const double mid = 0.5 * (lo + hi);
    (poly.value(origin + mid * dir) <= t ? lo : hi) = mid;
  }
  return poly.true_distance(origin + hi * dir);
}

}  // namespace

double tube_radius(const PolygonDistance& poly, double t) {
  const double reach = std::pow(static_cast<double>(poly.segments().size()), 1.0 / poly.k()) * t;
  double radius = t;
  const auto& pts = poly.points();
  const int n = static_cast<int>(pts.size());
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d P = pts[j], Q = pts[(j + 1) % n];
    const Eigen::Vector3d s = Q - P;
    if (s.norm() < 1e-300) continue;
    const Eigen::Vector3d d = s.normalized();
    Eigen::Vector3d a, b;
    perpendicular_basis(d, a, b);
    for (int i = 0; i <= 8; ++i) {
      const Eigen::Vector3d origin = P + s * (i / 8.0);
      for (int q = 0; q < 16; ++q) {
        const double phi = 2.0 * M_PI * q / 16;
        radius = std::max(radius, ray_extent(poly, t, origin, std::cos(phi) * a + std::sin(phi) * b, reach));
      }
    }
    // Around the corner at P: directions in the end-cap half-space.
    for (int q = 0; q < 24; ++q) {
      const double phi = 2.0 * M_PI * q / 24;
      for (double tilt : {0.4, 0.8}) {
        const Eigen::Vector3d dir = (-tilt * d + std::cos(phi) * a + std::sin(phi) * b).normalized();
        radius = std::max(radius, ray_extent(poly, t, P, dir, reach));
      }
    }
  }
  return 1.02 * radius;
}

double segment_segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                                const Eigen::Vector3d& q1, Eigen::Vector3d* closest_p) {
  // Ericson, Real-Time Collision Detection, §5.1.9.
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double eps = 1e-300;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) {
    s = t = 0.0;
  } else if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 1e-14 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const Eigen::Vector3d cp = p0 + s * d1, cq = q0 + t * d2;
  if (closest_p) *closest_p = cp;
  return (cp - cq).norm();
}

TubeRadii tube_radii(const PolygonDistance& inner, double t_inner, const PolygonDistance& outer, double t_outer) {
  return {tube_radius(inner, t_inner), tube_radius(outer, t_outer)};
}

PreflightReport preflight_tubes(const PolygonDistance& inner, double t_inner, const PolygonDistance& outer,
                                double t_outer, const RigidMotion& motion) {
  return preflight_tubes(inner, outer, tube_radii(inner, t_inner, outer, t_outer), motion);
}

PreflightReport preflight_tubes(const PolygonDistance& inner, const PolygonDistance& outer, const TubeRadii& radii,
                                const RigidMotion& motion) {
  PreflightReport rep;
  rep.inner_radius = radii.inner;
  rep.outer_radius = radii.outer;
  // Largest speed of an inner polygon point: |D|, or θ·max |x − c|.
  double travel = 0.0;
  for (const auto& p : inner.points()) {
    travel = std::max(travel, motion.kind == RigidMotion::Kind::Rotation
                                  ? std::abs(motion.angle) * (p - motion.centre).norm()
                                  : motion.offset.norm());
  }
  const double step_len = 0.25 * std::min(rep.inner_radius, rep.outer_radius);
  // Clamped in double: travel / step_len may exceed int's range (a huge motion, a tiny radius).
  const int samples = static_cast<int>(std::clamp(std::ceil(travel / step_len), 16.0, 4096.0));
  rep.min_gap = std::numeric_limits<double>::infinity();
  const auto& ip = inner.points();
  const auto& op = outer.points();
  const int ni = static_cast<int>(ip.size()), no = static_cast<int>(op.size());
  // A pair of segments is no closer than |midpoint distance| − both half lengths; pairs whose bound
  // cannot beat the sample's smallest gap so far are skipped (the margin covers the bound's rounding; ties
  // are still evaluated). The finger stand-in's check took 0.24 ms, a fifth of its deformation.
  std::vector<Eigen::Vector3d> moved(ni), outer_mid(no);
  std::vector<double> inner_half(ni), outer_half(no);
  for (int j = 0; j < ni; ++j) inner_half[j] = 0.5 * (ip[(j + 1) % ni] - ip[j]).norm();
  double scale = 0.0;  // coordinate magnitude: the bound's rounding is absolute near a contact
  for (const auto& p : ip) scale = std::max(scale, p.cwiseAbs().maxCoeff() + motion.offset.norm() + motion.centre.norm());
  for (const auto& p : op) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  for (int m = 0; m < no; ++m) {
    outer_mid[m] = 0.5 * (op[m] + op[(m + 1) % no]);
    outer_half[m] = 0.5 * (op[(m + 1) % no] - op[m]).norm();
  }
  // The polygons' distance at time t; updates the report's smallest gap (ties: the earliest t).
  const auto gap_at = [&](double t) {
    const Eigen::Matrix3d R = motion.rotation_at(t);  // T_t(x) = R_t x + T_t(0): one rotation per sample
    const Eigen::Vector3d shift = motion.apply(Eigen::Vector3d::Zero(), t);
    for (int j = 0; j < ni; ++j) moved[j] = R * ip[j] + shift;
    double best = std::numeric_limits<double>::infinity();
    for (int j = 0; j < ni; ++j) {
      const Eigen::Vector3d mid = 0.5 * (moved[j] + moved[(j + 1) % ni]);
      for (int m = 0; m < no; ++m) {
        const double bound = (mid - outer_mid[m]).norm() - inner_half[j] - outer_half[m];
        if (bound - best > 1e-9 * (best + scale)) continue;  // by this sample's best only: g must be exact
        Eigen::Vector3d cp;
        const double g = segment_segment_distance(moved[j], moved[(j + 1) % ni], op[m], op[(m + 1) % no], &cp);
        best = std::min(best, g);
        if (g < rep.min_gap || (g == rep.min_gap && t < rep.time_of_min_gap)) {
          rep.min_gap = g;
          rep.time_of_min_gap = t;
          rep.where = cp;
        }
      }
    }
    return best;
  };
  // Every point of the moved inner polygon has speed ≤ travel, so the gap is travel-Lipschitz in t and its
  // minimum over [a, b] is at least (g_a + g_b − travel·(b − a))/2. An interval that this bound cannot
  // clear of r_i + r_o is bisected, so a long motion is not refused for its sampling alone. (From t = 1
  // down; of equal gaps gap_at keeps the earliest t.)
  const double needed = rep.inner_radius + rep.outer_radius;
  std::vector<double> g(static_cast<std::size_t>(samples) + 1);
  for (int k = samples; k >= 0; --k) g[k] = gap_at(static_cast<double>(k) / samples);
  int evaluations = samples + 1;
  constexpr int kMaxEvaluations = 1 << 16;
  const double finest = 1e-6 * needed;  // an interval whose travel is below this counts as touching
  bool certified = rep.min_gap > needed;
  struct Interval { double a, ga, b, gb; };
  const auto cleared = [&](const Interval& i) { return 0.5 * (i.ga + i.gb - travel * (i.b - i.a)) > needed; };
  std::vector<Interval> open;  // intervals not cleared yet; almost always none
  for (int k = 0; k < samples && certified; ++k) {
    const Interval first{static_cast<double>(k) / samples, g[k], static_cast<double>(k + 1) / samples, g[k + 1]};
    if (!cleared(first)) open.push_back(first);
    while (!open.empty() && certified) {
      const Interval i = open.back();
      open.pop_back();
      if (travel * (i.b - i.a) < finest || evaluations >= kMaxEvaluations) {
        certified = false;
        break;
      }
      const double m = 0.5 * (i.a + i.b), gm = gap_at(m);
      ++evaluations;
      if (gm <= needed) certified = false;
      for (const Interval& half : {Interval{i.a, i.ga, m, gm}, Interval{m, gm, i.b, i.gb}})
        if (!cleared(half)) open.push_back(half);
    }
  }
  rep.uniform_samples = samples + 1;
  rep.time_samples = evaluations;
  if (!certified) {
    rep.ok = false;
    rep.message = rep.min_gap <= needed
        ? detail::concat("the inner and outer tubes touch during the motion: at t = ", rep.time_of_min_gap, " near (",
                         rep.where.x(), ", ", rep.where.y(), ", ", rep.where.z(), ") the polygons are ", rep.min_gap,
                         " apart, less than the tube radii ", rep.inner_radius, " + ", rep.outer_radius,
                         "; move the boundaries apart, thin the tubes or reduce the motion")
        : detail::concat("the inner and outer tubes may touch during the motion: the polygons come within ", rep.min_gap,
                         " of each other (at t = ", rep.time_of_min_gap, ", tube radii ", rep.inner_radius, " + ",
                         rep.outer_radius, ") and ", evaluations, " time samples could not show a clearance between "
                         "samples; move the boundaries apart, thin the tubes or reduce the motion");
  }
  return rep;
}

}  // namespace vfsd
