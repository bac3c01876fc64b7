// The RK4 reference error of a VFSD result (issue 8's accuracy gate).
#include "deform/reference_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/errors.h"
#include "deform/vfsd_deformer.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

TEST(ReferenceError, IdentityMotionComparesWithTheRestMesh) {
  const auto P = test::cylinder_problem();
  const ReferenceError e = vfsd_reference_error(*P, 0.0, P->rest.V);
  EXPECT_EQ(e.max_relative, 0.0);
  EXPECT_EQ(e.samples, static_cast<int>(P->regions.count(Region::Support)));  // default: every support vertex
}

TEST(ReferenceError, MeasuresAKnownOffset) {
  const auto P = test::cylinder_problem();
  VfsdDeformer d({.kernel = KernelPath::Double});
  d.prepare(P);
  Positions moved = d.deform(1.0).positions;
  const ReferenceError base = vfsd_reference_error(*P, 1.0, moved, {.samples = 50, .rk4_steps = 1000});
  EXPECT_LT(base.max_relative, 2e-5);
  // Shift every support vertex by 1e-3 × diagonal: the error is that shift, up to the base error.
  for (int v : P->regions.vertices(Region::Support)) moved(v, 1) += 1e-3 * P->bbox_diagonal;
  const ReferenceError shifted = vfsd_reference_error(*P, 1.0, moved, {.samples = 50, .rk4_steps = 1000});
  EXPECT_NEAR(shifted.max_relative, 1e-3, base.max_relative + 1e-12);
  EXPECT_EQ(shifted.samples, 50);
  EXPECT_EQ(shifted.rk4_steps, 1000);
}

TEST(ReferenceError, RejectsBadInput) {
  const auto P = test::cylinder_problem();
  Positions few = P->rest.V.topRows(10);
  EXPECT_THROW(vfsd_reference_error(*P, 1.0, few), InvalidInput);
  EXPECT_THROW(vfsd_reference_error(*P, NAN, P->rest.V), InvalidInput);
  EXPECT_THROW(vfsd_reference_error(*P, 1.0, P->rest.V, {.samples = -1}), InvalidInput);
  EXPECT_THROW(vfsd_reference_error(*P, 1.0, P->rest.V, {.rk4_steps = -1}), InvalidInput);
  Positions bad = P->rest.V;
  bad.setConstant(NAN);
  EXPECT_THROW(vfsd_reference_error(*P, 0.0, bad, {.samples = 5}), InvalidInput);
  EXPECT_THROW(vfsd_reference_error(*P, 1.0, bad, {.samples = 5, .rk4_steps = 10}), InvalidInput);
}

}  // namespace
}  // namespace vfsd
