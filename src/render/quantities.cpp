#include "render/quantities.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/errors.h"

namespace vfsd::render {

const char* quantity_name(Quantity q) {
  switch (q) {
    case Quantity::Distortion: return "distortion";
    case Quantity::Area: return "area";
    case Quantity::Displacement: return "displacement";
  }
  return "?";
}

std::vector<double> vertex_quantity(const Mesh& rest, const Positions& X, Quantity q) {
  VFSD_CHECK(X.rows() == rest.V.rows(), "deformed mesh has ", X.rows(), " vertices, the rest mesh ", rest.V.rows());
  const int n = rest.num_vertices();
  std::vector<double> out(n, q == Quantity::Displacement ? 0.0 : 1.0);
  if (q == Quantity::Displacement) {
    for (int v = 0; v < n; ++v) out[v] = (X.row(v) - rest.V.row(v)).norm();
    return out;
  }
  std::vector<double> num(n, 0.0), den(n, 0.0);
  for (int f = 0; f < rest.num_faces(); ++f) {
    const int i = rest.F(f, 0), j = rest.F(f, 1), k = rest.F(f, 2);
    const Eigen::Vector3d a = rest.V.row(i), b = rest.V.row(j), c = rest.V.row(k);
    const Eigen::Vector3d A = X.row(i), B = X.row(j), C = X.row(k);
    const double area0 = 0.5 * (b - a).cross(c - a).norm();
    if (!(area0 > 0)) continue;
    double value = 1.0;
    if (q == Quantity::Area) {
      num[i] += 0.5 * (B - A).cross(C - A).norm();
      num[j] += 0.5 * (B - A).cross(C - A).norm();
      num[k] += 0.5 * (B - A).cross(C - A).norm();
      den[i] += area0, den[j] += area0, den[k] += area0;
      continue;
    }
    // Rest triangle in a 2-D frame, deformation gradient J = D · R⁻¹ (3×2), σ from JᵀJ.
    const Eigen::Vector3d e1 = (b - a).normalized();
    const Eigen::Vector3d e2 = (b - a).cross(c - a).cross(b - a).normalized();
    Eigen::Matrix2d R;
    R << (b - a).dot(e1), (c - a).dot(e1), (b - a).dot(e2), (c - a).dot(e2);
    Eigen::Matrix<double, 3, 2> D;
    D.col(0) = B - A;
    D.col(1) = C - A;
    const Eigen::Matrix<double, 3, 2> J = D * R.inverse();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(J.transpose() * J);
    const double s2 = std::sqrt(std::max(es.eigenvalues()(0), 0.0));
    const double s1 = std::sqrt(std::max(es.eigenvalues()(1), 0.0));
    value = s2 > 1e-12 * s1 ? std::min(s1 / s2, 100.0) : 100.0;
    for (int v : {i, j, k}) num[v] += area0 * value, den[v] += area0;
  }
  for (int v = 0; v < n; ++v)
    if (den[v] > 0) out[v] = num[v] / den[v];
  return out;
}

}  // namespace vfsd::render
