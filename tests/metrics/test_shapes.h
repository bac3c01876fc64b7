#pragma once
// Small procedural shapes and maps for the metrics tests.
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "core/errors.h"
#include "mesh/builtin.h"
#include "mesh/mesh.h"

namespace vfsd::test {

/// Icosphere of radius r: an icosahedron subdivided `levels` times, vertices projected to the sphere.
inline Mesh make_icosphere(int levels, double r = 1.0) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> V = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> F = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                    {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                    {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (auto& v : V) v.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      V.push_back((V[a] + V[b]).normalized());
      return mid[key] = static_cast<int>(V.size()) - 1;
    };
    std::vector<Eigen::Vector3i> G;
    for (const auto& f : F) {
      const int a = midpoint(f(0), f(1)), b = midpoint(f(1), f(2)), c = midpoint(f(2), f(0));
      G.push_back({f(0), a, c});
      G.push_back({f(1), b, a});
      G.push_back({f(2), c, b});
      G.push_back({a, b, c});
    }
    F = G;
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  m.F.resize(static_cast<Eigen::Index>(F.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) m.V.row(i) = r * V[i].transpose();
  for (std::size_t i = 0; i < F.size(); ++i) m.F.row(i) = F[i].transpose();
  return m;
}

/// Distance from p to the closest point of the triangles (V, F), brute force (Ericson, Real-Time
/// Collision Detection §5.1.5).
inline double unsigned_distance(const Positions& V, const Faces& F, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    Eigen::Vector3d q;
    const Eigen::Vector3d bp = p - b, cp = p - c;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp), d5 = ab.dot(cp), d6 = ac.dot(cp);
    const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
    if (d1 <= 0 && d2 <= 0) q = a;
    else if (d3 >= 0 && d4 <= d3) q = b;
    else if (d6 >= 0 && d5 <= d6) q = c;
    else if (vc <= 0 && d1 >= 0 && d3 <= 0) q = a + d1 / (d1 - d3) * ab;
    else if (vb <= 0 && d2 >= 0 && d6 <= 0) q = a + d2 / (d2 - d6) * ac;
    else if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) q = b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    else q = a + (vb * ab + vc * ac) / (va + vb + vc);
    best = std::min(best, (p - q).norm());
  }
  return best;
}

/// Generalised winding number of p with respect to the closed, outward-oriented mesh (V, F): the sum of
/// the faces' signed solid angles / 4π (Van Oosterom and Strackee 1983); 1 inside, 0 outside.
inline double winding_number(const Positions& V, const Faces& F, const Eigen::Vector3d& p) {
  double sum = 0.0;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = Eigen::Vector3d(V.row(F(f, 0))) - p, b = Eigen::Vector3d(V.row(F(f, 1))) - p,
                          c = Eigen::Vector3d(V.row(F(f, 2))) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    sum += 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return sum / (4.0 * M_PI);
}

/// Applies a point map to every row.
template <class Map>
Positions apply(const Positions& V, Map&& map) {
  Positions W(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) W.row(i) = map(Eigen::Vector3d(V.row(i).transpose())).transpose();
  return W;
}

inline Eigen::Vector3d rigid(const Eigen::Vector3d& x) {
  static const Eigen::Matrix3d R = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return R * x + Eigen::Vector3d(0.3, -1.2, 2.5);
}
inline Eigen::Vector3d stretch_x(const Eigen::Vector3d& x) { return {1.2 * x.x(), x.y(), x.z()}; }
inline Eigen::Vector3d stretch_uniform(const Eigen::Vector3d& x) { return 1.2 * x; }
/// Twist about the z axis through (0.5, 0.5): angle 0.4·z (volume preserving, not conformal).
inline Eigen::Vector3d twist(const Eigen::Vector3d& x) {
  const double a = 0.4 * x.z();
  const double c = std::cos(a), s = std::sin(a), dx = x.x() - 0.5, dy = x.y() - 0.5;
  return {0.5 + c * dx - s * dy, 0.5 + s * dx + c * dy, x.z()};
}

/// A box 1×1×4 (make_box defaults with a coarser grid: 8×8×32 divisions).
inline Mesh test_box() { return make_box({.nx = 8, .ny = 8, .nz = 32}); }

}  // namespace vfsd::test
