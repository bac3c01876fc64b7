#include "datasets_gen/slicing.h"

#include <gtest/gtest.h>

#include <cmath>

#include "datasets_gen/boundary_placement.h"
#include "core/errors.h"
#include "mesh/builtin.h"

namespace vfsd::datasets {
namespace {

TEST(SlicingTest, CylinderSectionIsTheCircle) {
  CylinderSettings cs;
  cs.segments = 256;
  cs.rings = 40;
  const Mesh m = make_cylinder(cs);
  const auto curves = slice_mesh(m, Eigen::Vector3d(0, 0, 1.05), Eigen::Vector3d(0, 0, 1));
  ASSERT_EQ(curves.size(), 1u);
  ASSERT_TRUE(curves[0].closed);
  EXPECT_GE(curves[0].points.size(), 256u);
  for (const auto& p : curves[0].points) {
    EXPECT_NEAR(std::hypot(p.x(), p.y()), 1.0, 1e-3);
    EXPECT_NEAR(p.z(), 1.05, 1e-12);
  }
  // Section points lie on the surface (to round-off).
  EXPECT_LT(max_distance_to_surface(m, curves[0].points), 1e-9 * bounding_box_diagonal(m.V));
}

TEST(SlicingTest, PlaneMissingTheMeshGivesNothing) {
  const Mesh m = make_cylinder({});
  EXPECT_TRUE(slice_mesh(m, Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(0, 0, 1)).empty());
  EXPECT_THROW(slice_mesh(m, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::Zero()), InvalidInput);
}

TEST(SlicingTest, TwoLegsGiveTwoLoopsAndTheSeedPicks) {
  // Two cylinders side by side: a horizontal slice has two loops.
  CylinderSettings cs;
  cs.segments = 32;
  cs.rings = 16;
  Mesh a = make_cylinder(cs);
  Mesh m;
  m.V.resize(2 * a.num_vertices(), 3);
  m.F.resize(2 * a.num_faces(), 3);
  m.V.topRows(a.num_vertices()) = a.V;
  m.V.bottomRows(a.num_vertices()) = a.V.rowwise() + Eigen::RowVector3d(5, 0, 0);
  m.F.topRows(a.num_faces()) = a.F;
  m.F.bottomRows(a.num_faces()) = a.F.array() + a.num_vertices();
  const auto curves = slice_mesh(m, Eigen::Vector3d(0, 0, 2.1), Eigen::Vector3d(0, 0, 1));
  ASSERT_EQ(curves.size(), 2u);
  const auto loop = pick_loop(curves, Eigen::Vector3d(6, 0, 2.1), 1.0, "test");
  EXPECT_NEAR(points_radius(loop) > 0 ? loop[0].x() : 0, 5.0, 1.01);
  for (const auto& p : loop) EXPECT_GT(p.x(), 3.0);
}

}  // namespace
}  // namespace vfsd::datasets
