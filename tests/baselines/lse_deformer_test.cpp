#include "baselines/lse_deformer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "baseline_fixtures.h"
#include "baselines/polyharmonic_deformer.h"
#include "core/errors.h"

namespace vfsd {
namespace {

TEST(LseDeformer, ConstraintsAreExactAndTheResidualIsTiny) {
  for (const char* motion : {test::kBend90, test::kTranslate}) {
    auto p = test::cylinder_scenario(motion);
    LseDeformer d;
    d.prepare(p);
    for (double a : {0.5, 1.0}) {
      const DeformResult r = d.deform(a);
      for (int v = 0; v < p->rest.num_vertices(); ++v) {
        if (p->regions.is_rigid(v)) {
          ASSERT_EQ((r.positions.row(v).transpose() - p->rigid_target(v, a)).norm(), 0.0) << v;
        } else if (p->regions.labels[v] != Region::Support) {
          ASSERT_EQ((r.positions.row(v) - p->rest.V.row(v)).norm(), 0.0) << v;
        }
      }
      EXPECT_LT(d.last_residual(), 1e-10);
    }
  }
}

TEST(LseDeformer, ZeroAmountReproducesTheRestShape) {
  auto p = test::cylinder_scenario(test::kBend90);
  for (bool cot : {false, true}) {
    LseDeformer d(LseSettings{.cotangent_weights = cot});
    d.prepare(p);
    EXPECT_LT((d.deform(0.0).positions - p->rest.V).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(LseDeformer, RigidMotionOfTheWholeMeshIsExact) {
  const Mesh cyl = make_builtin_mesh("builtin:cylinder?segments=16&rings=8");
  auto p = test::hand_problem(cyl, [](int) { return Region::InnerBand; },
                              RigidMotion::rotation({0, 1, 0}, 0.7, {0, 0, 1}));
  LseDeformer d;
  d.prepare(p);
  const DeformResult r = d.deform(1.0);
  for (int v = 0; v < cyl.num_vertices(); ++v) ASSERT_EQ((r.positions.row(v).transpose() - p->rigid_target(v, 1.0)).norm(), 0.0);
}

/// Mean over interior support vertices of ‖δ′_i − R_i δ_i‖ / mean‖δ_i‖, δ the uniform Laplacian
/// coordinate and R_i the smallest rotation taking the rest vertex normal to the deformed one: how
/// well the bumps follow the local rotation of the surface.
double detail_error(const Problem& p, const Positions& X, int nx, int ny) {
  const Positions N0 = vertex_normals(p.rest.V, p.rest.F), N1 = vertex_normals(X, p.rest.F);
  auto delta = [&p](const Positions& P, int v) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int u : p.adjacency[v]) c += P.row(u).transpose();
    return Eigen::Vector3d(P.row(v).transpose() - c / p.adjacency[v].size());
  };
  double err = 0.0, scale = 0.0;
  int count = 0;
  for (int v = 0; v < p.rest.num_vertices(); ++v) {
    const int i = v % nx, j = v / nx;
    if (p.regions.labels[v] != Region::Support || j == 0 || j == ny - 1 || i == 0 || i == nx - 1) continue;
    const Eigen::Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(N0.row(v)), Eigen::Vector3d(N1.row(v))).toRotationMatrix();
    const Eigen::Vector3d d0 = delta(p.rest.V, v), d1 = delta(X, v);
    err += (d1 - R * d0).norm();
    scale += d0.norm();
    ++count;
  }
  return err / scale;
}

// Bumpy strip 4 × 1 (81 × 21), z = 0.04 sin(2πx·2) sin(2πy·2); x ≤ 0.5 fixed, x ≥ 3.5 handle, the
// handle rotated 45° about the y axis through (3.5, 0, 0). Thin plate translates the bumps without
// rotating them; LSE rotates them with the one-rings. Measured relative detail error: LSE 0.087,
// thin plate 0.199.
TEST(LseDeformer, RestoresDetailsBetterThanThinPlateUnderRotation) {
  const int nx = 81, ny = 21;
  Mesh m = test::grid_mesh(nx, ny, 4.0, 1.0, [](double x, double y) {
    return 0.04 * std::sin(2 * M_PI * 2 * x) * std::sin(2 * M_PI * 2 * y);
  });
  auto p = test::hand_problem(m, [&m](int v) { const double x = m.V(v, 0); return x <= 0.5 + 1e-9 ? Region::Fixed : x >= 3.5 - 1e-9 ? Region::Handle : Region::Support; },
                              RigidMotion::rotation({0, -1, 0}, M_PI / 4, {3.5, 0, 0}));
  LseDeformer lse;
  lse.prepare(p);
  PolyharmonicDeformer tp(PolyharmonicSettings{.order = 2});
  tp.prepare(p);
  const double e_lse = detail_error(*p, lse.deform(1.0).positions, nx, ny);
  const double e_tp = detail_error(*p, tp.deform(1.0).positions, nx, ny);
  std::printf("detail error: lse %.4f, thin-plate %.4f\n", e_lse, e_tp);
  EXPECT_LT(e_lse, 0.7 * e_tp);
}

TEST(LseDeformer, BadInputNamesTheMethod) {
  auto p = test::hand_problem(test::grid_mesh(11, 3, 1.0, 0.2, [](double, double) { return 0.0; }),
                              [](int v) { return v % 11 < 5 ? Region::OuterBand : Region::InnerBand; },
                              RigidMotion::translation({0, 0, 1}, {0, 0, 0}));
  LseDeformer d;
  try {
    d.prepare(p);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("lse: empty support"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfsd
