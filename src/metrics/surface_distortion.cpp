#include "metrics/surface_distortion.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/errors.h"
#include "metrics/region_checks.h"

namespace vfsd {

Eigen::Vector2d triangle_singular_values(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                         const Eigen::Vector3d& A, const Eigen::Vector3d& B, const Eigen::Vector3d& C) {
  // Orthonormal frame of the rest triangle; rest edges in 2D; F = [E1 E2]·[e1 e2]^-1 (3×2).
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d t1 = e1.normalized();
  const Eigen::Vector3d n = e1.cross(e2);
  const Eigen::Vector3d t2 = n.cross(e1).normalized();
  Eigen::Matrix2d M;
  M << e1.dot(t1), e2.dot(t1), e1.dot(t2), e2.dot(t2);
  Eigen::Matrix<double, 3, 2> E;
  E.col(0) = B - A;
  E.col(1) = C - A;
  const Eigen::Matrix<double, 3, 2> F = E * M.inverse();
  // Singular values from the 2×2 Gram matrix (closed form, robust for symmetric PSD).
  const Eigen::Matrix2d G = F.transpose() * F;
  const double tr = G.trace(), det = std::max(0.0, G.determinant());
  const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
  const double l1 = 0.5 * tr + disc;
  const double l2 = std::max(0.0, 0.5 * tr - disc);
  const double s1 = std::sqrt(l1);
  // σ₂ = sqrt(det)/σ₁ is more accurate than sqrt(l2) when l2 ≪ l1.
  const double s2 = s1 > 0.0 ? std::sqrt(det) / s1 : std::sqrt(l2);
  return {s1, s2};
}

Eigen::Vector3d singular_values(const Eigen::Matrix3d& F) {
  return Eigen::JacobiSVD<Eigen::Matrix3d>(F).singularValues();
}

namespace {

struct FaceValue {
  double area_log;   // |ln(A'/A)|
  double conformal;  // σ1/σ2, capped
  double weight;     // rest area
};

DistortionStats stats_of(std::vector<FaceValue> v) {
  DistortionStats s;
  s.faces = static_cast<int>(v.size());
  if (v.empty()) return s;
  double wsum = 0.0, al = 0.0, cf = 0.0;
  for (const auto& x : v) {
    wsum += x.weight;
    al += x.weight * x.area_log;
    cf += x.weight * x.conformal;
    s.area_log_max = std::max(s.area_log_max, x.area_log);
    s.conformal_max = std::max(s.conformal_max, x.conformal);
  }
  s.area_log_mean = al / wsum;
  s.conformal_mean = cf / wsum;
  std::sort(v.begin(), v.end(), [](const FaceValue& a, const FaceValue& b) { return a.conformal < b.conformal; });
  double acc = 0.0;
  s.conformal_p95 = v.back().conformal;
  for (const auto& x : v) {
    acc += x.weight;
    if (acc >= 0.95 * wsum) {
      s.conformal_p95 = x.conformal;
      break;
    }
  }
  return s;
}

}  // namespace

SurfaceDistortion evaluate_surface_distortion(const Mesh& rest, const Positions& deformed,
                                              const std::vector<unsigned char>* support_face,
                                              SurfaceDistortionFaces* faces) {
  VFSD_CHECK(deformed.rows() == rest.V.rows(), "evaluate_surface_distortion: ", deformed.rows(),
             " deformed positions for ", rest.V.rows(), " rest vertices");
  VFSD_CHECK(!support_face || static_cast<Eigen::Index>(support_face->size()) == rest.F.rows(),
             "evaluate_surface_distortion: ", support_face ? support_face->size() : 0, " support flags for ",
             rest.F.rows(), " faces");
  SurfaceDistortion out;
  const double diag = bounding_box_diagonal(rest.V);
  const double min_area = 1e-14 * diag * diag;
  const int nf = rest.num_faces();

  // Per-vertex local rotation (Kabsch of the closed one-ring) for the rigid-invariant flip test.
  const auto adjacency = vertex_adjacency(rest.F, rest.num_vertices());
  std::vector<Eigen::Matrix3d> R(static_cast<std::size_t>(rest.num_vertices()), Eigen::Matrix3d::Identity());
  std::vector<int> ring;
  for (int v = 0; v < rest.num_vertices(); ++v) {
    if (adjacency[v].size() < 2) continue;
    ring.assign(adjacency[v].begin(), adjacency[v].end());
    ring.push_back(v);
    R[v] = best_rigid_fit(rest.V, deformed, ring).linear();
  }

  std::vector<FaceValue> all, sup;
  all.reserve(nf);
  if (faces) {
    faces->area_log.assign(static_cast<std::size_t>(nf), 0.0);
    faces->conformal.assign(static_cast<std::size_t>(nf), 1.0);
    faces->rest_area.assign(static_cast<std::size_t>(nf), 0.0);
    faces->flipped.assign(static_cast<std::size_t>(nf), 0);
  }
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3d a = rest.V.row(rest.F(f, 0)), b = rest.V.row(rest.F(f, 1)), c = rest.V.row(rest.F(f, 2));
    const Eigen::Vector3d A = deformed.row(rest.F(f, 0)), B = deformed.row(rest.F(f, 1)), C = deformed.row(rest.F(f, 2));
    const Eigen::Vector3d n0 = (b - a).cross(c - a), n1 = (B - A).cross(C - A);
    const double area0 = 0.5 * n0.norm();
    if (area0 <= min_area) {
      ++out.degenerate_rest_faces;
      continue;
    }
    const Eigen::Vector3d u0 = n0.normalized();
    const double n1_norm = n1.norm();
    if (n1_norm > 0.0) {
      const Eigen::Vector3d u1 = n1 / n1_norm;
      double aligned = 0.0;
      for (int k = 0; k < 3; ++k) aligned += (R[rest.F(f, k)] * u0).dot(u1);
      out.flipped_faces += aligned < 0.0;
      if (aligned < 0.0) out.flipped_face_list.push_back(f);
      if (faces) faces->flipped[static_cast<std::size_t>(f)] = aligned < 0.0;
      out.flipped_faces_vs_rest += u0.dot(u1) < 0.0;
    }
    const Eigen::Vector2d s = triangle_singular_values(a, b, c, A, B, C);
    FaceValue fv;
    fv.weight = area0;
    const double ratio = s(0) * s(1);
    fv.area_log = ratio > 0.0 ? std::abs(std::log(ratio)) : std::log(kConformalCap);
    out.collapsed_faces += is_collapsed(s(0), s(1));
    fv.conformal = conformal_ratio(s(0), s(1));
    if (faces) {
      faces->area_log[static_cast<std::size_t>(f)] = fv.area_log;
      faces->conformal[static_cast<std::size_t>(f)] = fv.conformal;
      faces->rest_area[static_cast<std::size_t>(f)] = area0;
    }
    all.push_back(fv);
    if (support_face && (*support_face)[f]) sup.push_back(fv);
  }
  out.all = stats_of(std::move(all));
  out.support = stats_of(std::move(sup));
  return out;
}

}  // namespace vfsd
