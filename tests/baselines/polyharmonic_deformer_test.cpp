#include "baselines/polyharmonic_deformer.h"

#include <gtest/gtest.h>

#include <cmath>

#include "baseline_fixtures.h"
#include "core/errors.h"
#include "deform/vfsd_deformer.h"

namespace vfsd {
namespace {

std::unique_ptr<PolyharmonicDeformer> make(int k, bool basis = true) {
  return std::make_unique<PolyharmonicDeformer>(PolyharmonicSettings{.order = k, .use_basis = basis});
}

// Flat strip, columns 0..4 fixed, 16..20 handle: the harmonic displacement is linear in x between
// columns 4 and 16. The cotangent Laplacian has linear precision on planar meshes (the boundary rows
// too, since ∇d is tangent to the long edges), so the discrete solution is exact up to round-off.
TEST(PolyharmonicDeformer, MembraneReproducesTheLinearHarmonicSolutionOnAFlatStrip) {
  const int nx = 21;
  const Eigen::Vector3d D(0.1, 0.3, 0.5);
  auto p = test::hand_problem(test::grid_mesh(nx, 5, 1.0, 0.2, [](double, double) { return 0.0; }),
                              [nx](int v) { const int i = v % nx; return i <= 4 ? Region::Fixed : i >= 16 ? Region::Handle : Region::Support; },
                              RigidMotion::translation(D, {0, 0, 0}));
  auto d = make(1);
  d->prepare(p);
  const DeformResult r = d->deform(1.0);
  for (int v = 0; v < p->rest.num_vertices(); ++v) {
    const int i = v % nx;
    const double s = std::clamp((i - 4) / 12.0, 0.0, 1.0);
    const Eigen::Vector3d expected = p->rest.V.row(v).transpose() + s * D;
    EXPECT_NEAR((r.positions.row(v).transpose() - expected).norm(), 0.0, 1e-12) << "vertex " << v;
  }
}

// Cylinder side (R 1, height 4, 32×40), vertices with z <= 1 fixed, z >= 3 handle: d = D (z − 1)/2 is
// harmonic on the (flat) cylinder. On the polyhedral cylinder the cotangent Laplacian of z vanishes
// at side vertices by the symmetry of the rings, so the discrete solution is linear in z; measured
// max error 3.6e-15 (round-off), asserted < 1e-10.
TEST(PolyharmonicDeformer, MembraneReproducesTheLinearHarmonicSolutionOnACylinder) {
  const Mesh cyl = make_builtin_mesh("builtin:cylinder?segments=32&rings=40&cap_rings=3");
  const Eigen::Vector3d D(0.0, 0.8, 0.4);
  auto p = test::hand_problem(cyl, [&cyl](int v) { const double z = cyl.V(v, 2); return z <= 1.0 + 1e-9 ? Region::Fixed : z >= 3.0 - 1e-9 ? Region::Handle : Region::Support; },
                              RigidMotion::translation(D, {0, 0, 0}));
  auto d = make(1);
  d->prepare(p);
  const DeformResult r = d->deform(1.0);
  double err = 0.0;
  for (int v = 0; v < cyl.num_vertices(); ++v) {
    const double s = std::clamp((cyl.V(v, 2) - 1.0) / 2.0, 0.0, 1.0);
    err = std::max(err, (r.positions.row(v) - cyl.V.row(v) - s * D.transpose()).norm());
  }
  std::printf("membrane cylinder harmonic error: %.3e\n", err);
  EXPECT_LT(err, 1e-10);
}

TEST(PolyharmonicDeformer, ConstraintsAreExactAndTheResidualIsTiny) {
  for (const char* motion : {test::kBend90, test::kTranslate}) {
    auto p = test::cylinder_scenario(motion);
    for (int k = 1; k <= 3; ++k)
      for (bool basis : {true, false}) {
        auto d = make(k, basis);
        d->prepare(p);
        for (double a : {0.5, 1.0}) {
          const DeformResult r = d->deform(a);
          for (int v = 0; v < p->rest.num_vertices(); ++v) {
            if (p->regions.is_rigid(v)) {
              ASSERT_EQ((r.positions.row(v).transpose() - p->rigid_target(v, a)).norm(), 0.0) << v;
            } else if (p->regions.labels[v] != Region::Support) {
              ASSERT_EQ((r.positions.row(v) - p->rest.V.row(v)).norm(), 0.0) << v;
            }
          }
          EXPECT_LT(d->last_residual(), 1e-10) << "k " << k << " basis " << basis;
          EXPECT_GT(d->setup_ms(), 0.0);
          EXPECT_EQ(r.normals.rows(), p->rest.num_vertices());
        }
      }
  }
}

TEST(PolyharmonicDeformer, BasisAndBackSubstitutionAgree) {
  auto p = test::cylinder_scenario(test::kBend90);
  for (int k = 1; k <= 3; ++k) {
    auto a = make(k, true), b = make(k, false);
    a->prepare(p);
    b->prepare(p);
    const double diff = (a->deform(0.7).positions - b->deform(0.7).positions).cwiseAbs().maxCoeff();
    EXPECT_LT(diff, 1e-9) << "k " << k;
  }
}

TEST(PolyharmonicDeformer, RigidMotionOfTheWholeMeshIsExact) {
  const Mesh cyl = make_builtin_mesh("builtin:cylinder?segments=16&rings=8");
  auto p = test::hand_problem(cyl, [](int) { return Region::Handle; },
                              RigidMotion::rotation({1, 1, 0}, 1.2, {0.3, 0, 2}));
  for (int k = 1; k <= 3; ++k) {
    auto d = make(k);
    d->prepare(p);
    const DeformResult r = d->deform(1.0);
    for (int v = 0; v < cyl.num_vertices(); ++v) ASSERT_EQ((r.positions.row(v).transpose() - p->rigid_target(v, 1.0)).norm(), 0.0);
  }
}

/// Largest change of the dihedral angle (angle between the two face normals) over interior edges with
/// an end on the support's boundary ring (a support vertex next to a constrained one, or vice versa).
double boundary_normal_jump(const Problem& p, const Positions& X) {
  const Mesh& m = p.rest;
  auto face_normal = [&m](const Positions& P, int f) {
    const Eigen::Vector3d a = P.row(m.F(f, 0)), b = P.row(m.F(f, 1)), c = P.row(m.F(f, 2));
    return Eigen::Vector3d((b - a).cross(c - a).normalized());
  };
  std::vector<char> ring(m.num_vertices(), 0);
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int u : p.adjacency[v])
      if ((p.regions.labels[v] == Region::Support) != (p.regions.labels[u] == Region::Support)) ring[v] = 1;
  std::map<std::pair<int, int>, std::vector<int>> edge_faces;
  for (int f = 0; f < m.num_faces(); ++f)
    for (int i = 0; i < 3; ++i) {
      const int a = m.F(f, i), b = m.F(f, (i + 1) % 3);
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  double jump = 0.0;
  for (const auto& [e, fs] : edge_faces) {
    if (fs.size() != 2 || !(ring[e.first] || ring[e.second])) continue;
    const double rest = std::acos(std::clamp(face_normal(m.V, fs[0]).dot(face_normal(m.V, fs[1])), -1.0, 1.0));
    const double def = std::acos(std::clamp(face_normal(X, fs[0]).dot(face_normal(X, fs[1])), -1.0, 1.0));
    jump = std::max(jump, std::abs(def - rest));
  }
  return jump;
}

// Translated handle on the cylinder: membrane (C0) kinks at the band boundaries, thin plate (C1)
// does not. Measured on 32×40: membrane 0.274 rad, thin plate 0.065 rad, minimal variation 0.034 rad.
TEST(PolyharmonicDeformer, ThinPlateIsC1AcrossTheBoundaryWhereMembraneIsNot) {
  auto p = test::cylinder_scenario(test::kTranslate);
  double jump[4];
  for (int k = 1; k <= 3; ++k) {
    auto d = make(k);
    d->prepare(p);
    jump[k] = boundary_normal_jump(*p, d->deform(1.0).positions);
  }
  std::printf("boundary normal jump [rad]: membrane %.4f, thin-plate %.4f, minimal-variation %.4f\n", jump[1], jump[2], jump[3]);
  EXPECT_LT(jump[2], 0.5 * jump[1]);
  EXPECT_LT(jump[3], 0.5 * jump[1]);
}

// 90° bend of the cylinder (32×40): the linear methods do not preserve volume, VFSD does.
// Measured |ΔV/V|: vfsd 0.069%, membrane 32.8%, thin-plate 20.6%, minimal-variation 16.8%.
TEST(PolyharmonicDeformer, LinearMethodsChangeTheVolumeMoreThanVfsdOnABend) {
  auto p = test::cylinder_scenario(test::kBend90);
  const double v0 = signed_volume(p->rest.V, p->rest.F);
  auto change = [&](Deformer& d) {
    d.prepare(p);
    return std::abs(signed_volume(d.deform(1.0).positions, p->rest.F) - v0) / v0;
  };
  VfsdDeformer vfsd;
  const double cv = change(vfsd);
  for (int k = 1; k <= 3; ++k) {
    auto d = make(k);
    const double c = change(*d);
    std::printf("|dV/V| %s %.4f%% vs vfsd %.4f%%\n", d->method().c_str(), 100 * c, 100 * cv);
    EXPECT_GT(c, cv) << d->method();
  }
}

TEST(PolyharmonicDeformer, BadInputNamesTheMethod) {
  EXPECT_THROW(PolyharmonicDeformer(PolyharmonicSettings{.order = 4}), InvalidInput);
  const int nx = 11;
  auto p = test::hand_problem(test::grid_mesh(nx, 3, 1.0, 0.2, [](double, double) { return 0.0; }),
                              [nx](int v) { return v % nx < 5 ? Region::Fixed : Region::Handle; },
                              RigidMotion::translation({0, 0, 1}, {0, 0, 0}));
  for (int k = 1; k <= 3; ++k) {
    auto d = make(k);
    try {
      d->prepare(p);
      FAIL() << "no exception";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(d->method()), std::string::npos) << e.what();
    }
  }
  auto d = make(1);
  EXPECT_THROW(d->deform(1.0), InvalidInput);  // before prepare
}

}  // namespace
}  // namespace vfsd
