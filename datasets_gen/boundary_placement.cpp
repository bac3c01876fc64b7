#include "datasets_gen/boundary_placement.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <numeric>

#include "core/errors.h"

namespace vfsd::datasets {

namespace {
double point_segment(const Eigen::Vector3d& x, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - x).norm();
}
}  // namespace

double closed_polyline_distance(const std::vector<Eigen::Vector3d>& curve, const Eigen::Vector3d& x) {
  double best = std::numeric_limits<double>::infinity();
  const std::size_t n = curve.size();
  for (std::size_t i = 0; i < n; ++i) best = std::min(best, point_segment(x, curve[i], curve[(i + 1) % n]));
  return best;
}

std::vector<Eigen::Vector3d> pick_loop(const std::vector<SectionCurve>& curves, const Eigen::Vector3d& seed,
                                       double max_seed_distance, const std::string& what, double* seed_distance) {
  VFSD_CHECK(!curves.empty(), what, ": the slice misses the mesh (the plane does not cut the surface)");
  double best = std::numeric_limits<double>::infinity();
  const SectionCurve* pick = nullptr;
  for (const auto& c : curves) {
    if (!c.closed || c.points.size() < 3) continue;
    Eigen::Vector3d ctr = Eigen::Vector3d::Zero();
    for (const auto& p : c.points) ctr += p;
    ctr /= static_cast<double>(c.points.size());
    const double d = std::min(closed_polyline_distance(c.points, seed), (ctr - seed).norm());
    if (d < best) {
      best = d;
      pick = &c;
    }
  }
  VFSD_CHECK(pick != nullptr, what, ": the slice has ", curves.size(),
             " section curve(s) but none is a closed loop (the plane crosses an open border)");
  VFSD_CHECK(best <= max_seed_distance, what, ": the seed is far from any section loop (nearest loop at distance ",
             best, " > allowed ", max_seed_distance, ")");
  if (seed_distance) *seed_distance = best;
  return pick->points;
}

std::vector<Eigen::Vector3d> resample_loop(const std::vector<Eigen::Vector3d>& curve, int n, double corner_deg) {
  VFSD_CHECK(n >= 3, "resample: need at least 3 points, got ", n);
  const int m = static_cast<int>(curve.size());
  VFSD_CHECK(m >= 3, "resample: degenerate section loop (", m, " points)");
  std::vector<double> cum(m + 1, 0.0);
  for (int i = 0; i < m; ++i) cum[i + 1] = cum[i] + (curve[(i + 1) % m] - curve[i]).norm();
  const double total = cum[m];
  VFSD_CHECK(total > 0, "resample: section loop has zero length");
  // Corners: the turning angle between the incoming and outgoing directions.
  const double cos_limit = std::cos(corner_deg * std::numbers::pi / 180.0);
  std::vector<int> corners;
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector3d in = curve[i] - curve[(i + m - 1) % m], out = curve[(i + 1) % m] - curve[i];
    if (in.norm() <= 0 || out.norm() <= 0) continue;
    if (in.normalized().dot(out.normalized()) < cos_limit) corners.push_back(i);
  }
  const auto at = [&](double s) {  // point at arc length s (mod total)
    s = std::fmod(std::fmod(s, total) + total, total);
    const int i = std::clamp(static_cast<int>(std::upper_bound(cum.begin(), cum.end(), s) - cum.begin()) - 1, 0, m - 1);
    const double len = cum[i + 1] - cum[i];
    const double u = len > 0 ? (s - cum[i]) / len : 0.0;
    return Eigen::Vector3d(curve[i] + u * (curve[(i + 1) % m] - curve[i]));
  };
  std::vector<Eigen::Vector3d> out;
  if (corners.empty() || static_cast<int>(corners.size()) > n) {
    for (int k = 0; k < n; ++k) out.push_back(at(total * k / n));
    return out;
  }
  // Spread n − #corners extra points over the spans between consecutive corners.
  const int c = static_cast<int>(corners.size());
  std::vector<double> span(c);
  for (int j = 0; j < c; ++j) {
    const double a = cum[corners[j]], b = cum[corners[(j + 1) % c]];
    span[j] = j + 1 < c ? b - a : total - a + b;
    if (c == 1) span[j] = total;
  }
  const int extra = n - c;
  std::vector<int> add(c, 0);
  std::vector<std::pair<double, int>> rem;
  int used = 0;
  for (int j = 0; j < c; ++j) {
    const double want = extra * span[j] / total;
    add[j] = static_cast<int>(std::floor(want));
    used += add[j];
    rem.emplace_back(want - add[j], j);
  }
  std::sort(rem.begin(), rem.end(), [](auto a, auto b) { return a.first > b.first; });
  for (int k = 0; k < extra - used; ++k) ++add[rem[k % c].second];
  for (int j = 0; j < c; ++j) {
    const double a = cum[corners[j]];
    out.push_back(curve[corners[j]]);
    for (int k = 1; k <= add[j]; ++k) out.push_back(at(a + span[j] * k / (add[j] + 1)));
  }
  return out;
}

double points_radius(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(points.size());
  double s = 0.0;
  for (const auto& p : points) s += (p - c).norm();
  return s / static_cast<double>(points.size());
}

double polygon_sag(const std::vector<Eigen::Vector3d>& polygon, const std::vector<Eigen::Vector3d>& curve) {
  double worst = 0.0;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 1; k < 8; ++k) {
      const Eigen::Vector3d x = polygon[i] + (polygon[(i + 1) % n] - polygon[i]) * (k / 8.0);
      worst = std::max(worst, closed_polyline_distance(curve, x));
    }
  return worst;
}

namespace {
// Vertices of the edges that cross the plane on `curve`.
std::vector<int> crossing_vertices(const Mesh& mesh, const std::vector<std::vector<int>>& adjacency,
                                   const Eigen::Vector3d& p0, const Eigen::Vector3d& normal,
                                   const std::vector<Eigen::Vector3d>& curve) {
  const Eigen::Vector3d n = normal.normalized();
  const int nv = mesh.num_vertices();
  std::vector<double> sd(nv);
  for (int v = 0; v < nv; ++v) sd[v] = n.dot(mesh.V.row(v).transpose() - p0);
  const double tol = 1e-7 * std::max(1e-300, bounding_box_diagonal(mesh.V));
  std::vector<char> mark(nv, 0);
  for (int a = 0; a < nv; ++a)
    for (int b : adjacency[a]) {
      if (b <= a) continue;
      if (sd[a] * sd[b] > 0 || (sd[a] == 0 && sd[b] == 0)) continue;
      const double u = sd[a] / (sd[a] - sd[b]);
      const Eigen::Vector3d x = mesh.V.row(a).transpose() + u * (mesh.V.row(b) - mesh.V.row(a)).transpose();
      if (closed_polyline_distance(curve, x) <= tol) mark[a] = mark[b] = 1;
    }
  std::vector<int> out;
  for (int v = 0; v < nv; ++v)
    if (mark[v]) out.push_back(v);
  return out;
}
}  // namespace

double local_edge_length(const Mesh& mesh, const std::vector<std::vector<int>>& adjacency,
                         const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal,
                         const std::vector<Eigen::Vector3d>& curve) {
  double h = 0.0;
  for (int v : crossing_vertices(mesh, adjacency, plane_point, plane_normal, curve))
    for (int w : adjacency[v]) h = std::max(h, (mesh.V.row(v) - mesh.V.row(w)).norm());
  return h;
}

std::vector<char> vertices_near_curve(const Mesh& mesh, const std::vector<Eigen::Vector3d>& curve, double radius) {
  std::vector<char> near(mesh.num_vertices(), 0);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& p : curve) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= radius;
  hi.array() += radius;
  for (int v = 0; v < mesh.num_vertices(); ++v) {
    const Eigen::Vector3d x = mesh.V.row(v).transpose();
    if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) continue;
    near[v] = closed_polyline_distance(curve, x) <= radius;
  }
  return near;
}

ThresholdChoice choose_threshold(double edge_length, double radius, const ThresholdRule& rule) {
  VFSD_CHECK(rule.factor > 1.0, "threshold_factor must be > 1 (2t must exceed the local edge length), got ",
             rule.factor);
  VFSD_CHECK(rule.max_ratio > 0, "max_ratio must be > 0, got ", rule.max_ratio);
  ThresholdChoice c;
  c.edge_bound = 0.5 * rule.factor * edge_length;
  c.thin_bound = rule.max_ratio * radius;
  c.threshold = rule.ratio ? *rule.ratio * radius : std::max(c.edge_bound, rule.min_ratio * radius);
  c.separating = c.threshold >= c.edge_bound;
  c.thin = c.threshold <= c.thin_bound * (1.0 + 1e-12);
  return c;
}

int farthest_handle_vertex(const Mesh& mesh, const std::vector<std::vector<int>>& adjacency,
                           const Eigen::Vector3d& plane_point, const Eigen::Vector3d& plane_normal,
                           const std::vector<Eigen::Vector3d>& curve) {
  const Eigen::Vector3d n = plane_normal.normalized();
  const auto sd = [&](int v) { return n.dot(mesh.V.row(v).transpose() - plane_point); };
  std::vector<char> seen(mesh.num_vertices(), 0);
  std::deque<int> queue;
  for (int v : crossing_vertices(mesh, adjacency, plane_point, plane_normal, curve))
    if (sd(v) > 0 && !seen[v]) {
      seen[v] = 1;
      queue.push_back(v);
    }
  int best = -1;
  double best_d = -std::numeric_limits<double>::infinity();
  while (!queue.empty()) {
    const int v = queue.front();
    queue.pop_front();
    if (sd(v) > best_d) {
      best_d = sd(v);
      best = v;
    }
    for (int w : adjacency[v])
      if (!seen[w] && sd(w) > 0) {
        seen[w] = 1;
        queue.push_back(w);
      }
  }
  return best;
}

}  // namespace vfsd::datasets
