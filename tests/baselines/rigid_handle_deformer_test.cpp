// rigid-handle, the comparison's floor: H ∪ I exactly on the motion, everything else exactly at rest.
#include "baselines/rigid_handle_deformer.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/errors.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

bool bit_identical_row(const Positions& a, const Positions& b, int v) {
  return (a.row(v).array() == b.row(v).array()).all();
}

TEST(RigidHandleDeformer, RigidVerticesFollowTheMotionAndTheRestStays) {
  const auto p = test::cylinder_problem();
  ASSERT_GT(p->regions.count(Region::Support), 0);
  RigidHandleDeformer d;
  EXPECT_EQ(d.method(), "rigid-handle");
  d.prepare(p);
  for (double amount : {0.5, 1.0}) {
    const DeformResult r = d.deform(amount);
    ASSERT_EQ(r.positions.rows(), p->rest.num_vertices());
    EXPECT_FALSE(r.integration.has_value());
    const RigidMotion motion = p->motion.scaled(amount);
    for (int v = 0; v < p->rest.num_vertices(); ++v) {
      if (p->regions.is_rigid(v)) {
        const Eigen::Vector3d expected = motion.apply(p->rest.V.row(v).transpose());
        ASSERT_LE((r.positions.row(v).transpose() - expected).norm(), 1e-12 * p->bbox_diagonal) << amount << " " << v;
      } else {
        // S, O and Fx: the rest coordinates themselves, not merely close to them.
        ASSERT_TRUE(bit_identical_row(r.positions, p->rest.V, v)) << amount << " " << v;
      }
    }
    ASSERT_EQ(r.normals.rows(), p->rest.num_vertices());
    for (int v = 0; v < p->rest.num_vertices(); ++v) ASSERT_NEAR(r.normals.row(v).norm(), 1.0, 1e-12) << v;
  }
}

TEST(RigidHandleDeformer, ZeroAmountGivesTheRestMesh) {
  const auto p = test::cylinder_problem();
  RigidHandleDeformer d;
  d.prepare(p);
  const DeformResult r = d.deform(0.0);
  EXPECT_TRUE((r.positions.array() == p->rest.V.array()).all());
}

TEST(RigidHandleDeformer, NormalsCanBeSkipped) {
  const auto p = test::cylinder_problem();
  RigidHandleDeformer d({.compute_normals = false});
  d.prepare(p);
  EXPECT_EQ(d.deform(1.0).normals.rows(), 0);
}

TEST(RigidHandleDeformer, DeformBeforePrepareAndBadInputsThrow) {
  RigidHandleDeformer d;
  EXPECT_THROW(d.deform(1.0), InvalidInput);
  EXPECT_THROW(d.prepare(nullptr), InvalidInput);
  auto p = test::cylinder_problem();
  p->regions.labels.pop_back();
  EXPECT_THROW(d.prepare(p), InvalidInput);
  EXPECT_THROW(d.deform(1.0), InvalidInput);  // the failed prepare() left it unprepared
  d.prepare(test::cylinder_problem());
  EXPECT_THROW(d.deform(std::numeric_limits<double>::quiet_NaN()), InvalidInput);
}

}  // namespace
}  // namespace vfsd
