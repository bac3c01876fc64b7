#include "datasets_gen/real_meshes.h"

#include <gtest/gtest.h>

#include <cstdlib>

#include "datasets_gen/mesh_checks.h"
#include "fixtures.h"
#include "mesh/builtin.h"
#include "mesh/io.h"

namespace vfsd::datasets {
namespace {

TEST(MeshChecksTest, ProceduralShapesAreCleanAndFlipIsDetected) {
  Mesh m = make_capsule({0.5, 3.0, 16});
  const MeshCheck c = check_mesh(m);
  EXPECT_TRUE(c.closed);
  EXPECT_TRUE(c.manifold);
  ASSERT_TRUE(c.outward.has_value());
  EXPECT_TRUE(*c.outward);
  EXPECT_FALSE(c.self_intersecting);
  EXPECT_FALSE(fix_orientation(m, c));
  Mesh inside_out = m;
  inside_out.F.col(1).swap(inside_out.F.col(2));
  const MeshCheck ci = check_mesh(inside_out);
  ASSERT_TRUE(ci.outward.has_value());
  EXPECT_FALSE(*ci.outward);
  EXPECT_TRUE(fix_orientation(inside_out, ci));
  EXPECT_TRUE(*check_mesh(inside_out).outward);
}

TEST(MeshChecksTest, SelfIntersectionsAreCounted) {
  // Two overlapping boxes in one mesh.
  const Mesh a = make_box({1, 1, 1, 2, 2, 2});
  Mesh m;
  m.V.resize(2 * a.num_vertices(), 3);
  m.F.resize(2 * a.num_faces(), 3);
  m.V.topRows(a.num_vertices()) = a.V;
  m.V.bottomRows(a.num_vertices()) = a.V.rowwise() + Eigen::RowVector3d(0.3, 0.3, 0.3);
  m.F.topRows(a.num_faces()) = a.F;
  m.F.bottomRows(a.num_faces()) = a.F.array() + a.num_vertices();
  const MeshCheck c = check_mesh(m);
  EXPECT_TRUE(c.self_intersecting);
  EXPECT_GT(c.self_intersection_pairs, 0);
}

TEST(MeshChecksTest, LoopSubdivisionGrowsByTheEdgeCount) {
  const Mesh m = make_capsule({0.5, 3.0, 16});
  const Mesh s = loop_subdivide(m, 1);
  const int edges = 3 * m.num_faces() / 2;
  EXPECT_EQ(s.num_vertices(), m.num_vertices() + edges);
  EXPECT_EQ(s.num_faces(), 4 * m.num_faces());
  EXPECT_TRUE(check_mesh(s).closed);
}

TEST(RealMeshesTest, CgalDemoHandAndHead) {
  const auto archive = cgal_demo_archive();
  if (archive.empty()) GTEST_SKIP() << "libcgal-demo is not installed (/usr/share/doc/libcgal-demo/data.tar.gz)";
  test::ScratchDir dir;
  const std::string cmd = "tar xzf " + archive.string() + " -C " + dir.path().string() +
                          " data/meshes/hand.off data/meshes/head.off";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const auto src = dir.path() / "data" / "meshes";
  const ImportedMesh hand = import_mesh(src, "hand", dir.path() / "out");
  EXPECT_TRUE(hand.rest.closed);
  EXPECT_TRUE(hand.rest.manifold);
  EXPECT_EQ(hand.rest.vertices, 1197);
  const ImportedMesh head = import_mesh(src, "head", dir.path() / "out");
  EXPECT_TRUE(head.flipped) << "the head ships inside-out";
  ASSERT_TRUE(head.fixed.outward.has_value());
  EXPECT_TRUE(*head.fixed.outward);
  write_mesh_report({hand, head}, dir.path() / "out");
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "out" / "report.md"));
  EXPECT_EQ(read_mesh(dir.path() / "out" / "head.off").num_vertices(), 1487);
}

}  // namespace
}  // namespace vfsd::datasets
