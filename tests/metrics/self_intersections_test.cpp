#include "metrics/self_intersections.h"

#include <gtest/gtest.h>

#include "core/errors.h"
#include "test_shapes.h"

namespace vfsd {
namespace {

/// Two outward-oriented tetrahedra: A with its face (0,2,1) on the plane z = 0 (normal −z), B apart
/// above it with apex (vertex 7) pointing down. `apex_z` places B's apex.
Mesh two_tetrahedra(double apex_z) {
  Mesh m;
  m.V.resize(8, 3);
  m.V << 0, 0, 0, 2, 0, 0, 0, 2, 0, 0.5, 0.5, -1,  // A: base on z = 0, apex below
      0.2, 0.2, 3, 0.9, 0.2, 3, 0.2, 0.9, 3, 0.45, 0.45, apex_z;  // B: base at z = 3, apex at apex_z
  m.F.resize(8, 3);
  // A: apex 3 below the base triangle 0,1,2; outward faces.
  m.F << 0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0,
      // B: base 4,5,6 at the top (normal +z), apex 7 below.
      4, 5, 6, 4, 7, 5, 5, 7, 6, 6, 7, 4;
  // Orient each tetrahedron outward (the test relies on closed meshes only, but keep it tidy).
  for (int t = 0; t < 2; ++t) {
    Mesh one{m.V, m.F.middleRows(4 * t, 4)};
    if (signed_volume(one.V, one.F) < 0)
      for (int f = 4 * t; f < 4 * t + 4; ++f) std::swap(m.F(f, 1), m.F(f, 2));
  }
  return m;
}

TEST(SelfIntersections, CleanBoxHasNone) {
  const Mesh box = test::test_box();
  const auto r = evaluate_self_intersections(box, box.V);
  ASSERT_TRUE(r.available) << r.null_reason;
  EXPECT_EQ(r.rest_pairs, 0);
  EXPECT_EQ(r.deformed_pairs, 0);
  EXPECT_EQ(r.new_pairs, 0);
}

TEST(SelfIntersections, RigidMotionCreatesNone) {
  const Mesh s = test::make_icosphere(3);
  const auto r = evaluate_self_intersections(s, test::apply(s.V, test::rigid));
  EXPECT_EQ(r.deformed_pairs, 0);
  EXPECT_EQ(r.new_pairs, 0);
}

TEST(SelfIntersections, PushThroughGivesExactNewPairs) {
  // B's apex pushed through the interior of A's top face (0,1,2 at z = 0) to z = −0.1, staying inside
  // A: each of B's 3 faces around the apex crosses A's top face and nothing else → exactly 3 pairs,
  // none sharing a vertex, all new.
  const Mesh rest = two_tetrahedra(1.0);
  const Mesh pushed = two_tetrahedra(-0.1);
  const auto r = evaluate_self_intersections(rest, pushed.V, {.keep_pairs = true});
  ASSERT_TRUE(r.available) << r.null_reason;
  EXPECT_EQ(r.rest_pairs, 0);
  EXPECT_EQ(r.deformed_pairs, 3);
  EXPECT_EQ(r.deformed_strict, 3);
  EXPECT_EQ(r.new_pairs, 3);
  EXPECT_EQ(r.new_strict, 3);
  ASSERT_EQ(r.deformed_pair_list.size(), 3u);
  for (const auto& [f, g] : r.deformed_pair_list) EXPECT_EQ(f, 0);  // all against A's top face
  const ColoredMesh cm = intersection_highlight_mesh(rest.F, pushed.V, r);
  EXPECT_EQ(cm.mesh.num_vertices(), 3 * rest.num_faces());
  EXPECT_EQ(cm.vertex_colors[0][0], 230);  // face 0 is red
  EXPECT_EQ(cm.vertex_colors[3 * 4][0], 200);  // B's base is grey
}

TEST(SelfIntersections, PreexistingPairsAreNotNew) {
  const Mesh rest = two_tetrahedra(-0.1);  // intersecting at rest (like CGAL's dragon)
  const auto r = evaluate_self_intersections(rest, test::apply(rest.V, test::rigid));
  EXPECT_EQ(r.rest_pairs, 3);
  EXPECT_EQ(r.deformed_pairs, 3);
  EXPECT_EQ(r.new_pairs, 0);
}

TEST(SelfIntersections, CapIsReported) {
  const Mesh rest = two_tetrahedra(1.0);
  const Mesh pushed = two_tetrahedra(-0.1);
  const auto r = evaluate_self_intersections(rest, pushed.V, {.max_pairs = 2});
  EXPECT_TRUE(r.capped);
  EXPECT_EQ(r.deformed_pairs, 2);
}

TEST(SelfIntersections, NonManifoldIsUnavailableNotWrong) {
  Mesh box = test::test_box();
  Mesh bad{box.V, Faces(box.F.rows() + 1, 3)};
  bad.F.topRows(box.F.rows()) = box.F;
  bad.F.row(box.F.rows()) = box.F.row(0);  // a duplicated face
  const auto r = evaluate_self_intersections(bad, bad.V);
  EXPECT_FALSE(r.available);
  EXPECT_FALSE(r.null_reason.empty());
}

TEST(SelfIntersections, BadSettingsThrow) {
  const Mesh box = test::test_box();
  EXPECT_THROW(evaluate_self_intersections(box, box.V, {.max_pairs = 0}), InvalidInput);
}

}  // namespace
}  // namespace vfsd
