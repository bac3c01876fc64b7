#include "metrics/region_checks.h"

#include <gtest/gtest.h>

#include <numeric>

#include "core/errors.h"
#include "test_shapes.h"

namespace vfsd {
namespace {

TEST(RegionChecks, RigidMotionHasZeroRigidityError) {
  const Mesh s = test::make_icosphere(2);
  std::vector<int> all(s.num_vertices());
  std::iota(all.begin(), all.end(), 0);
  const Positions W = test::apply(s.V, test::rigid);
  EXPECT_LT(rigidity_error(s.V, W, all, 2.0), 1e-13);
  const Eigen::Isometry3d T = best_rigid_fit(s.V, W, all);
  EXPECT_NEAR((T * Eigen::Vector3d(0.1, 0.2, 0.3) - test::rigid({0.1, 0.2, 0.3})).norm(), 0.0, 1e-12);
}

TEST(RegionChecks, StretchHasPositiveRigidityError) {
  const Mesh s = test::make_icosphere(2);
  std::vector<int> all(s.num_vertices());
  std::iota(all.begin(), all.end(), 0);
  EXPECT_GT(rigidity_error(s.V, test::apply(s.V, test::stretch_x), all, 2.0), 0.01);
}

TEST(RegionChecks, FixedDisplacementIsRelative) {
  const Mesh box = test::test_box();
  Positions W = box.V;
  W(5, 1) += 0.3;
  const double diag = bounding_box_diagonal(box.V);
  EXPECT_NEAR(max_displacement(box.V, W, {4, 5, 6}, diag), 0.3 / diag, 1e-15);
  EXPECT_EQ(max_displacement(box.V, W, {4, 6}, diag), 0.0);
  EXPECT_THROW(max_displacement(box.V, W, {4}, 0.0), InvalidInput);
  EXPECT_THROW(best_rigid_fit(box.V, W, {}), InvalidInput);
}

}  // namespace
}  // namespace vfsd
