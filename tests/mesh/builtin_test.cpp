#include "mesh/builtin.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/errors.h"
#include "mesh/validate.h"

namespace vfsd {
namespace {

using ::testing::HasSubstr;

/// Volume of the prism over the regular n-gon inscribed in the circle of radius r.
double inscribed_prism_volume(double r, double h, int n) {
  return 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n) * h;
}

void expect_closed_manifold_single(const Mesh& m) {
  validate_mesh(m, "builtin");
  const MeshReport r = analyze_mesh(m);
  EXPECT_TRUE(r.closed()) << r.boundary_edges << " boundary, " << r.non_manifold_edges << " non-manifold edges";
  EXPECT_TRUE(r.manifold()) << r.non_manifold_vertices << " non-manifold vertices";
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.isolated_vertices, 0);
  EXPECT_EQ(r.degenerate_faces, 0);
}

TEST(BuiltinTest, CylinderDocumentedCount) {
  // R = 1, h = 4, rings = 40: spacing 0.1, cap_rings = round(1/0.1) - 1 = 9.
  const Mesh m = make_cylinder({1.0, 4.0, 32, 40, -1});
  EXPECT_EQ(m.num_vertices(), 32 * 41 + 2 * (1 + 32 * 9));
  EXPECT_EQ(m.num_vertices(), 1890);
  // Euler characteristic 2 for a closed genus-0 surface: F = 2V - 4.
  EXPECT_EQ(m.num_faces(), 2 * m.num_vertices() - 4);
  expect_closed_manifold_single(m);
}

TEST(BuiltinTest, CylinderGeometry) {
  const double R = 1.5, h = 3.0;
  const int n = 24;
  const Mesh m = make_cylinder({R, h, n, 10, -1});
  // Side rows at z = j h / rings, all side vertices on the circle, caps at z = 0 and z = h.
  for (int v = 0; v < m.num_vertices(); ++v) {
    const double z = m.V(v, 2);
    EXPECT_GE(z, 0.0);
    EXPECT_LE(z, h);
    const double rho = std::hypot(m.V(v, 0), m.V(v, 1));
    EXPECT_LE(rho, R * (1 + 1e-15));
  }
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(std::hypot(m.V(j * n + i, 0), m.V(j * n + i, 1)), R, 1e-15);
      EXPECT_NEAR(m.V(j * n + i, 2), j * h / 10, 1e-15);
    }
}

TEST(BuiltinTest, CylinderVolumePositiveAndExactForInscribedPrism) {
  for (int segments : {3, 8, 64}) {
    const double R = 1.0, h = 4.0;
    const Mesh m = make_cylinder({R, h, segments, 20, -1});
    const double vol = signed_volume(m.V, m.F);
    const double prism = inscribed_prism_volume(R, h, segments);
    EXPECT_GT(vol, 0.0);
    // The mesh is exactly the inscribed prism (planar caps): only rounding differs.
    EXPECT_NEAR(vol / prism, 1.0, 1e-12) << "segments " << segments;
    // Against the analytic cylinder: relative deficit 1 - sin(x)/x <= x^2/6, x = 2 pi / n.
    const double x = 2.0 * std::numbers::pi / segments;
    const double exact = std::numbers::pi * R * R * h;
    EXPECT_LE(exact - vol, exact * x * x / 6.0 + 1e-12);
    EXPECT_GE(exact - vol, 0.0);
    expect_closed_manifold_single(m);
  }
}

TEST(BuiltinTest, CylinderExplicitCapRings) {
  for (int cap_rings : {0, 1, 5}) {
    const Mesh m = make_cylinder({1.0, 2.0, 16, 4, cap_rings});
    EXPECT_EQ(m.num_vertices(), 16 * 5 + 2 * (1 + 16 * cap_rings));
    expect_closed_manifold_single(m);
    EXPECT_NEAR(signed_volume(m.V, m.F) / inscribed_prism_volume(1.0, 2.0, 16), 1.0, 1e-12);
  }
}

TEST(BuiltinTest, CylinderDefaults) {
  // Defaults: R 1, h 4, 64 segments, 80 rings; spacing 0.05 -> 19 cap rings.
  const Mesh m = make_cylinder({});
  EXPECT_EQ(m.num_vertices(), 64 * 81 + 2 * (1 + 64 * 19));
}

TEST(BuiltinTest, BoxCountsAndVolume) {
  const BoxSettings s{1.0, 2.0, 3.0, 3, 4, 5};
  const Mesh m = make_box(s);
  EXPECT_EQ(m.num_vertices(), 2 * (3 * 4 + 4 * 5 + 5 * 3) + 2);
  EXPECT_EQ(m.num_faces(), 4 * (3 * 4 + 4 * 5 + 5 * 3));
  EXPECT_NEAR(signed_volume(m.V, m.F), 6.0, 6.0 * 1e-12);
  expect_closed_manifold_single(m);
  // Every vertex lies on the surface of [0,1]x[0,2]x[0,3].
  for (int v = 0; v < m.num_vertices(); ++v) {
    const auto p = m.V.row(v);
    const bool on = p.x() == 0 || p.x() == 1 || p.y() == 0 || p.y() == 2 || p.z() == 0 || p.z() == 3;
    EXPECT_TRUE(on) << "vertex " << v;
  }
}

TEST(BuiltinTest, BoxPaperSize) {
  // The paper's bending bar has 47,296 vertices: nx = ny = 16... per DESIGN; check the default grid.
  const Mesh m = make_box({});
  EXPECT_EQ(m.num_vertices(), 2 * (16 * 16 + 16 * 64 + 64 * 16) + 2);
  EXPECT_NEAR(signed_volume(m.V, m.F), 4.0, 4.0 * 1e-12);
  expect_closed_manifold_single(m);
}

TEST(BuiltinTest, MinimalBox) {
  const Mesh m = make_box({1, 1, 1, 1, 1, 1});
  EXPECT_EQ(m.num_vertices(), 8);
  EXPECT_EQ(m.num_faces(), 12);
  EXPECT_NEAR(signed_volume(m.V, m.F), 1.0, 1e-15);
  expect_closed_manifold_single(m);
}

TEST(BuiltinTest, SpecParsing) {
  EXPECT_TRUE(is_builtin_spec("builtin:box"));
  EXPECT_FALSE(is_builtin_spec("meshes/builtin:box.off"));
  const Mesh c = make_builtin_mesh("builtin:cylinder?radius=1&height=4&segments=32&rings=40");
  EXPECT_EQ(c.num_vertices(), 1890);
  const Mesh c2 = make_builtin_mesh("builtin:cylinder?segments=8&rings=2&cap_rings=0&radius=0.5&height=1");
  EXPECT_EQ(c2.num_vertices(), 8 * 3 + 2);
  const Mesh b = make_builtin_mesh("builtin:box?size_x=1&size_y=1&size_z=2&nx=2&ny=2&nz=4");
  EXPECT_EQ(b.num_vertices(), 2 * (4 + 8 + 8) + 2);
  EXPECT_NEAR(signed_volume(b.V, b.F), 2.0, 1e-12);
  EXPECT_EQ(make_builtin_mesh("builtin:box").num_vertices(), make_box({}).num_vertices());
}

void expect_invalid(const std::string& spec, const std::string& fragment) {
  try {
    make_builtin_mesh(spec);
    ADD_FAILURE() << "no exception for " << spec;
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr(spec));
    EXPECT_THAT(e.what(), HasSubstr(fragment));
  }
}

TEST(BuiltinTest, SpecErrors) {
  expect_invalid("builtin:sphere", "unknown builtin mesh 'sphere'");
  expect_invalid("builtin:box?depth=2", "key 'depth'");
  expect_invalid("builtin:cylinder?segments=abc", "key 'segments'");
  expect_invalid("builtin:cylinder?segments=3.5", "key 'segments'");
  expect_invalid("builtin:cylinder?segments=2", "key 'segments'");
  expect_invalid("builtin:cylinder?radius=-1", "key 'radius'");
  expect_invalid("builtin:cylinder?radius=0", "key 'radius'");
  expect_invalid("builtin:cylinder?height=nan", "key 'height'");
  expect_invalid("builtin:cylinder?rings=0", "key 'rings'");
  expect_invalid("builtin:cylinder?cap_rings=-2", "key 'cap_rings'");
  expect_invalid("builtin:box?nx=0", "key 'nx'");
  expect_invalid("builtin:box?size_y=-3", "key 'size_y'");
  expect_invalid("builtin:box?nz", "key 'nz'");
  expect_invalid("builtin:box?nx=1&nx=2", "key 'nx'");
  expect_invalid("builtin:box?nx=99999999999", "key 'nx'");
  expect_invalid("builtin:box?nx=10000&ny=10000&nz=10000", "limit");
  expect_invalid("builtin:cylinder?segments=100000&rings=100000", "limit");
  // A tiny spacing makes the automatic cap ring count huge.
  expect_invalid("builtin:cylinder?radius=1000&height=1&rings=1000", "cap_rings");
}

TEST(BuiltinTest, SettingsValidatedInCode) {
  EXPECT_THROW(make_cylinder({1.0, 1.0, 2, 1, -1}), InvalidInput);
  EXPECT_THROW(make_box({1, 1, 1, 0, 1, 1}), InvalidInput);
}

}  // namespace
}  // namespace vfsd
