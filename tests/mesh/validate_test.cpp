#include "mesh/validate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "core/errors.h"
#include "mesh/builtin.h"

namespace vfsd {
namespace {

using ::testing::HasSubstr;

Mesh tetrahedron() {
  Mesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  return m;
}

void expect_invalid(const Mesh& m, const std::string& fragment) {
  try {
    validate_mesh(m, "thing.off");
    ADD_FAILURE() << "no exception, expected: " << fragment;
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("thing.off"));
    EXPECT_THAT(e.what(), HasSubstr(fragment));
  }
}

TEST(ValidateTest, AcceptsGoodMesh) { EXPECT_NO_THROW(validate_mesh(tetrahedron(), "tet")); }

TEST(ValidateTest, RejectsEmpty) {
  expect_invalid(Mesh{}, "no vertices");
  Mesh m = tetrahedron();
  m.F.resize(0, 3);
  expect_invalid(m, "no faces");
}

TEST(ValidateTest, RejectsNonFiniteNamingVertex) {
  Mesh m = tetrahedron();
  m.V(2, 1) = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(m, "vertex 2");
  m = tetrahedron();
  m.V(3, 0) = std::numeric_limits<double>::infinity();
  expect_invalid(m, "vertex 3");
}

TEST(ValidateTest, RejectsOutOfRangeAndRepeatedIndices) {
  Mesh m = tetrahedron();
  m.F(1, 2) = 4;
  expect_invalid(m, "face 1 has vertex index 4");
  m.F(1, 2) = -1;
  expect_invalid(m, "face 1 has vertex index -1");
  m = tetrahedron();
  m.F(3, 2) = m.F(3, 0);
  expect_invalid(m, "face 3 repeats");
}

TEST(ValidateTest, ClosedTetrahedronReport) {
  const MeshReport r = analyze_mesh(tetrahedron());
  EXPECT_EQ(r.vertices, 4);
  EXPECT_EQ(r.faces, 4);
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.boundary_edges, 0);
  EXPECT_EQ(r.isolated_vertices, 0);
  EXPECT_EQ(r.degenerate_faces, 0);
}

TEST(ValidateTest, OpenMeshCountsBoundaryEdgesOnce) {
  Mesh m = tetrahedron();
  m.F.conservativeResize(3, 3);  // drop one face: a triangle hole of 3 edges
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.boundary_edges, 3);
  EXPECT_FALSE(r.closed());
  EXPECT_TRUE(r.manifold());
}

TEST(ValidateTest, TwoSeparateTetrahedraAndIsolatedVertex) {
  const Mesh a = tetrahedron();
  Mesh m;
  m.V.resize(9, 3);
  m.V.topRows(4) = a.V;
  m.V.middleRows(4, 4) = a.V.array() + 3.0;
  m.V.row(8) << 10, 10, 10;
  m.F.resize(8, 3);
  m.F.topRows(4) = a.F;
  m.F.bottomRows(4) = a.F.array() + 4;
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.isolated_vertices, 1);
  EXPECT_TRUE(r.closed());
}

TEST(ValidateTest, BowtieVertexIsNonManifold) {
  // Two triangles touching only at vertex 0: two fans around it.
  Mesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, -1, 0, 0, -1, -1, 0;
  m.F.resize(2, 3);
  m.F << 0, 1, 2, 0, 3, 4;
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.non_manifold_vertices, 1);
  EXPECT_EQ(r.non_manifold_edges, 0);
  EXPECT_EQ(r.boundary_edges, 6);
  EXPECT_FALSE(r.manifold());
  EXPECT_EQ(r.components, 1);
}

TEST(ValidateTest, TwoTetrahedraSharingAVertex) {
  // Closed (every edge twice) yet non-manifold at the shared vertex.
  const Mesh a = tetrahedron();
  Mesh m;
  m.V.resize(7, 3);
  m.V.topRows(4) = a.V;
  m.V.bottomRows(3) = -a.V.bottomRows(3);
  m.F.resize(8, 3);
  m.F.topRows(4) = a.F;
  Faces b = a.F;
  for (int f = 0; f < 4; ++f)
    for (int c = 0; c < 3; ++c) b(f, c) = b(f, c) == 0 ? 0 : b(f, c) + 3;
  m.F.bottomRows(4) = b;
  const MeshReport r = analyze_mesh(m);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.non_manifold_vertices, 1);
  EXPECT_FALSE(r.manifold());
  EXPECT_EQ(r.components, 1);
}

TEST(ValidateTest, NonManifoldEdgeAndDegenerateFace) {
  // Three triangles on edge (0,1); one more face is degenerate (collinear).
  Mesh m;
  m.V.resize(6, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 2, 0, 0;
  m.F.resize(4, 3);
  m.F << 0, 1, 2, 1, 0, 3, 0, 1, 4, 0, 1, 5;
  const MeshReport r = analyze_mesh(m);
  EXPECT_EQ(r.non_manifold_edges, 1);
  EXPECT_EQ(r.degenerate_faces, 1);
  EXPECT_FALSE(r.closed());
}

TEST(ValidateTest, BuiltinsAreClosed) {
  const MeshReport r = analyze_mesh(make_cylinder({1.0, 1.0, 10, 3, 2}));
  EXPECT_TRUE(r.closed());
  EXPECT_TRUE(r.manifold());
}

}  // namespace
}  // namespace vfsd
