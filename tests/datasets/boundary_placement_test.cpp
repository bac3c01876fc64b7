#include "datasets_gen/boundary_placement.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/errors.h"
#include "datasets_gen/slicing.h"
#include "mesh/builtin.h"

namespace vfsd::datasets {
namespace {

TEST(BoundaryPlacementTest, ResampledPointsLieOnTheSurface) {
  const Mesh m = make_capsule({0.5, 3.0, 40});
  const auto curves = slice_mesh(m, Eigen::Vector3d(0.1, 0, 2.03), Eigen::Vector3d(0.3, 0, 1).normalized());
  const auto loop = pick_loop(curves, Eigen::Vector3d(0, 0, 2), 1.0, "test");
  const auto poly = resample_loop(loop, 16);
  ASSERT_EQ(poly.size(), 16u);
  // Stated tolerance: the section lies on the triangles up to round-off, 1e-9 × bbox diagonal.
  EXPECT_LT(max_distance_to_surface(m, poly), 1e-9 * bounding_box_diagonal(m.V));
  for (const auto& p : poly) EXPECT_LT(closed_polyline_distance(loop, p), 1e-12);
  // Evenly spread along a smooth loop.
  double lmin = 1e9, lmax = 0;
  for (int i = 0; i < 16; ++i) {
    const double l = (poly[(i + 1) % 16] - poly[i]).norm();
    lmin = std::min(lmin, l);
    lmax = std::max(lmax, l);
  }
  EXPECT_LT(lmax / lmin, 1.1);
}

TEST(BoundaryPlacementTest, BoxSectionKeepsItsCorners) {
  const Mesh m = make_box({1, 1, 4, 8, 8, 32});
  const auto curves = slice_mesh(m, Eigen::Vector3d(0, 0, 1.06), Eigen::Vector3d(0, 0, 1));
  const auto loop = pick_loop(curves, Eigen::Vector3d(0.5, 0.5, 1.06), 1.0, "test");
  const auto poly = resample_loop(loop, 8);
  ASSERT_EQ(poly.size(), 8u);
  int corners = 0;
  for (const auto& p : poly)
    corners += (std::abs(p.x()) < 1e-12 || std::abs(p.x() - 1) < 1e-12) && (std::abs(p.y()) < 1e-12 || std::abs(p.y() - 1) < 1e-12);
  EXPECT_EQ(corners, 4);
  EXPECT_LT(polygon_sag(poly, loop), 1e-12);  // chords run along the faces
}

TEST(BoundaryPlacementTest, LocalEdgeLengthAndThresholdRule) {
  CylinderSettings cs;
  cs.segments = 64;
  cs.rings = 40;  // side rows 0.1 apart, circumference edges 2π/64 ≈ 0.098, diagonals ≈ 0.14
  const Mesh m = make_cylinder(cs);
  const auto adj = vertex_adjacency(m.F, m.num_vertices());
  const Eigen::Vector3d p(0, 0, 2.05), n(0, 0, 1);
  const auto loop = pick_loop(slice_mesh(m, p, n), p, 1.0, "test");
  const double h = local_edge_length(m, adj, p, n, loop);
  EXPECT_NEAR(h, std::hypot(0.1, 2 * std::sin(M_PI / 64)), 1e-9);
  ThresholdRule rule;  // factor 1.5, t ≤ 0.15 R
  const auto c = choose_threshold(h, 1.0, rule);
  EXPECT_TRUE(c.separating);
  EXPECT_TRUE(c.thin);
  EXPECT_GE(2 * c.threshold, rule.factor * h - 1e-15);
  EXPECT_LE(c.threshold, 0.15);
  // Too coarse for both: flagged, never silently fattened.
  const auto coarse = choose_threshold(0.5, 1.0, rule);
  EXPECT_FALSE(coarse.thin);
  EXPECT_THROW(choose_threshold(h, 1.0, ThresholdRule{1.0}), InvalidInput);
  // An explicit ratio below the edge bound is not separating.
  ThresholdRule thin = rule;
  thin.ratio = 0.01;
  EXPECT_FALSE(choose_threshold(h, 1.0, thin).separating);
}

TEST(BoundaryPlacementTest, KnobIsTheFarthestHandleVertex) {
  const Mesh m = make_capsule({0.5, 3.0, 24});
  const auto adj = vertex_adjacency(m.F, m.num_vertices());
  const Eigen::Vector3d p(0, 0, 3.02), n(0, 0, 1);
  const auto loop = pick_loop(slice_mesh(m, p, n), p, 1.0, "test");
  const int k = farthest_handle_vertex(m, adj, p, n, loop);
  ASSERT_GE(k, 0);
  EXPECT_NEAR(m.V(k, 2), 4.0, 1e-12);  // the top pole
}

TEST(BoundaryPlacementTest, PickLoopErrors) {
  const Mesh m = make_cylinder({});
  const auto miss = slice_mesh(m, Eigen::Vector3d(0, 0, 9), Eigen::Vector3d(0, 0, 1));
  try {
    pick_loop(miss, Eigen::Vector3d(0, 0, 9), 1.0, "case A");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("case A: the slice misses the mesh"), std::string::npos) << e.what();
  }
  const auto hit = slice_mesh(m, Eigen::Vector3d(0, 0, 2.03), Eigen::Vector3d(0, 0, 1));
  try {
    pick_loop(hit, Eigen::Vector3d(40, 0, 2), 1.0, "case B");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("case B: the seed is far from any section loop"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfsd::datasets
