#include "baselines/laplacian_operators.h"

#include <gtest/gtest.h>

#include "baseline_fixtures.h"
#include "core/errors.h"
#include "mesh/builtin.h"

namespace vfsd {
namespace {

double surface_area(const Mesh& m) {
  double a = 0.0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const Eigen::Vector3d p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}

TEST(LaplacianOperators, MixedVoronoiAreasSumToSurfaceArea) {
  const Mesh cyl = make_builtin_mesh("builtin:cylinder?segments=32&rings=40");
  const Eigen::VectorXd A = mixed_voronoi_areas(cyl.V, cyl.F);
  EXPECT_NEAR(A.sum(), surface_area(cyl), 1e-10 * surface_area(cyl));
  EXPECT_GT(A.minCoeff(), 0.0);
  // obtuse triangles take the area/2, area/4 branch; the sum still matches
  const Mesh skew = test::grid_mesh(6, 3, 5.0, 0.3, [](double x, double) { return 0.0; });
  EXPECT_NEAR(mixed_voronoi_areas(skew.V, skew.F).sum(), 5.0 * 0.3, 1e-12);
}

TEST(LaplacianOperators, StiffnessIsSymmetricWithZeroRowSums) {
  const Mesh cyl = make_builtin_mesh("builtin:cylinder?segments=16&rings=10");
  const SparseMatrix L = cotangent_stiffness(cyl.V, cyl.F);
  EXPECT_NEAR((SparseMatrix(L.transpose()) - L).norm(), 0.0, 1e-12);
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(cyl.num_vertices());
  EXPECT_LT((L * ones).cwiseAbs().maxCoeff(), 1e-12);
  for (int v = 0; v < cyl.num_vertices(); ++v) EXPECT_GT(L.coeff(v, v), 0.0);
}

TEST(LaplacianOperators, LinearPrecisionOnAPlanarGrid) {
  // The cotangent Laplacian of a linear function vanishes at interior vertices of a planar mesh.
  const Mesh g = test::grid_mesh(9, 7, 2.0, 1.0, [](double, double) { return 0.0; });
  const SparseMatrix L = cotangent_stiffness(g.V, g.F);
  const Eigen::VectorXd f = 0.3 * g.V.col(0) - 1.7 * g.V.col(1);
  const Eigen::VectorXd Lf = L * f;
  for (int j = 1; j < 6; ++j)
    for (int i = 1; i < 8; ++i) EXPECT_NEAR(Lf(j * 9 + i), 0.0, 1e-12);
}

TEST(LaplacianOperators, DegenerateFaceIsNamed) {
  Mesh m = test::grid_mesh(3, 3, 1.0, 1.0, [](double, double) { return 0.0; });
  m.V.row(4) = m.V.row(0);  // face 0 = (0, 1, 4) collapses to a segment
  EXPECT_EQ(first_degenerate_face(m.V, m.F), 0);
  try {
    cotangent_stiffness(m.V, m.F);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("face 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mixed_voronoi_areas(m.V, m.F), InvalidInput);
}

}  // namespace
}  // namespace vfsd
