#include "baselines/laplacian_operators.h"

#include <cmath>
#include <vector>

#include "core/errors.h"

namespace vfsd {

namespace {

/// Cotangent of the angle at corner a of triangle (a, b, c), or NaN for a degenerate triangle.
double cot_at(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d u = b - a, v = c - a;
  const double s = u.cross(v).norm();
  if (!(s > 0.0)) return std::nan("");
  return u.dot(v) / s;
}

struct Corner {
  Eigen::Vector3d p[3];
  double cot[3];  ///< cot[i]: cotangent at corner i
};

Corner face_corners(const Positions& V, const Faces& F, int f) {
  Corner c;
  for (int i = 0; i < 3; ++i) c.p[i] = V.row(F(f, i)).transpose();
  for (int i = 0; i < 3; ++i) c.cot[i] = cot_at(c.p[i], c.p[(i + 1) % 3], c.p[(i + 2) % 3]);
  return c;
}

bool finite3(const double* x) { return std::isfinite(x[0]) && std::isfinite(x[1]) && std::isfinite(x[2]); }

[[noreturn]] void throw_degenerate(const char* what, const Faces& F, int f) {
  VFSD_THROW(InvalidInput, what, ": face ", f, " (vertices ", F(f, 0), ", ", F(f, 1), ", ", F(f, 2),
             ") is degenerate (zero area): its cotangent weights are not finite");
}

}  // namespace

int first_degenerate_face(const Positions& V, const Faces& F) {
  for (int f = 0; f < F.rows(); ++f)
    if (!finite3(face_corners(V, F, f).cot)) return f;
  return -1;
}

SparseMatrix cotangent_stiffness(const Positions& V, const Faces& F) {
  const int n = static_cast<int>(V.rows());
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(F.rows()) * 12);
  for (int f = 0; f < F.rows(); ++f) {
    const Corner c = face_corners(V, F, f);
    if (!finite3(c.cot)) throw_degenerate("cotangent weights", F, f);
    for (int i = 0; i < 3; ++i) {
      // the corner i is opposite edge (j, k)
      const int j = F(f, (i + 1) % 3), k = F(f, (i + 2) % 3);
      const double w = 0.5 * c.cot[i];
      t.emplace_back(j, k, -w);
      t.emplace_back(k, j, -w);
      t.emplace_back(j, j, w);
      t.emplace_back(k, k, w);
    }
  }
  SparseMatrix L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  L.makeCompressed();
  return L;
}

Eigen::VectorXd mixed_voronoi_areas(const Positions& V, const Faces& F) {
  Eigen::VectorXd A = Eigen::VectorXd::Zero(V.rows());
  for (int f = 0; f < F.rows(); ++f) {
    const Corner c = face_corners(V, F, f);
    if (!finite3(c.cot)) throw_degenerate("mixed Voronoi areas", F, f);
    const double area = 0.5 * (c.p[1] - c.p[0]).cross(c.p[2] - c.p[0]).norm();
    int obtuse = -1;
    for (int i = 0; i < 3; ++i)
      if (c.cot[i] < 0.0) obtuse = i;
    for (int i = 0; i < 3; ++i) {
      double a;
      if (obtuse < 0) {
        // Voronoi region of corner i: (|e_ij|² cot γ_k + |e_ik|² cot γ_j) / 8
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        a = ((c.p[j] - c.p[i]).squaredNorm() * c.cot[k] + (c.p[k] - c.p[i]).squaredNorm() * c.cot[j]) / 8.0;
      } else {
        a = i == obtuse ? area / 2.0 : area / 4.0;
      }
      A(F(f, i)) += a;
    }
  }
  return A;
}

}  // namespace vfsd
