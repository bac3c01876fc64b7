#include "datasets_gen/shapes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "mesh/builtin.h"
#include "mesh/validate.h"

namespace vfsd::datasets {
namespace {

void expect_closed_outward(const Mesh& m) {
  validate_mesh(m, "shape");
  const MeshReport r = analyze_mesh(m);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_EQ(r.components, 1);
  EXPECT_GT(signed_volume(m.V, m.F), 0.0);
}

TEST(ShapesTest, PaperBoxHasTheTableVertexCount) {
  const Mesh m = make_box(paper_box_settings());
  EXPECT_EQ(m.num_vertices(), 47296);
  expect_closed_outward(m);
  EXPECT_NEAR(signed_volume(m.V, m.F), 0.94 * 1.08 * 4.18, 1e-9);
  // Evenly tessellated: every grid cell is 0.02 wide on every face.
  EXPECT_NEAR(mean_edge_length(m.V, m.F), 0.02 * (2 + std::sqrt(2.0)) / 3, 1e-3);
}

TEST(ShapesTest, CombIsClosedWithThinTeeth) {
  const CombSettings s = comb_settings(20);
  const Mesh m = make_comb(s);
  expect_closed_outward(m);
  // Volume = spine + teeth, counted in lattice cells of size 1/20.
  const double h = 0.05;
  const int nx = 80, ny = 10, nz = 4, nt = 20, w = 2, g = 2, margin = 4;
  int teeth_cols = 0;
  for (int x = margin; x < nx - margin; ++x) teeth_cols += (x - margin) % (w + g) < w;
  const double cells = double(nx) * ny * nz + double(teeth_cols) * nt * nz;
  EXPECT_NEAR(signed_volume(m.V, m.F), cells * h * h * h, 1e-9);
  // The builtin spec builds the same mesh.
  const Mesh b = make_builtin_mesh(builtin_spec(s));
  EXPECT_EQ(b.num_vertices(), m.num_vertices());
  EXPECT_TRUE(b.V.isApprox(m.V));
}

TEST(ShapesTest, LegAndFingerCounts) {
  const Mesh leg = make_cylinder(leg_settings());
  EXPECT_EQ(leg.num_vertices(), 30942);
  expect_closed_outward(leg);
  const Mesh finger = make_capsule(finger_settings());
  EXPECT_EQ(finger.num_vertices(), 2774);
  expect_closed_outward(finger);
  const double r = 0.5, L = 3.0;
  EXPECT_NEAR(signed_volume(finger.V, finger.F), M_PI * r * r * L + 4.0 / 3.0 * M_PI * r * r * r, 0.02);  // inscribed polygons: −0.43 %
}

TEST(ShapesTest, ResolutionParameterScales) {
  const auto coarse = paper_shapes(0.5);
  const auto fine = paper_shapes(1.0);
  ASSERT_EQ(coarse.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT(coarse[i].mesh.num_vertices(), fine[i].mesh.num_vertices()) << coarse[i].name;
    expect_closed_outward(coarse[i].mesh);
    EXPECT_EQ(make_builtin_mesh(coarse[i].builtin).num_vertices(), coarse[i].mesh.num_vertices()) << coarse[i].builtin;
  }
}

TEST(ShapesTest, BuiltinSpecErrorsNameTheKey) {
  EXPECT_THROW(make_builtin_mesh("builtin:capsule?radius=0"), InvalidInput);
  EXPECT_THROW(make_builtin_mesh("builtin:comb?resolution=0"), InvalidInput);
  try {
    make_builtin_mesh("builtin:comb?teeth=3");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("key 'teeth'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfsd::datasets
