// The VFSD field of a problem (one construction for the deformer, the space map and the reference error).
#include "deform/problem_field.h"

#include <gtest/gtest.h>

#include "support/scenarios.h"

namespace vfsd {
namespace {

TEST(ProblemField, ScalesTheMotionByTheAmount) {
  const auto P = test::cylinder_problem();
  const DeformationField half = make_vfsd_field(*P, 0.5);
  EXPECT_NEAR(half.motion().angle, 0.5 * P->motion.angle, 1e-15);
  EXPECT_EQ(half.field().kind, FieldKind::Rotation);
  // Inside the inner tube the field is the rigid rotation of the scaled motion.
  const Eigen::Vector3d x = P->boundaries.inner.points()[0];
  const Eigen::Vector3d rigid = half.motion().angle * half.motion().axis.cross(x - half.motion().centre);
  EXPECT_LT((half.velocity(x, 0.0) - rigid).norm(), 1e-12);
}

TEST(ProblemField, QuadraticTwistWhenTheProblemAsksForIt) {
  auto P = test::cylinder_problem({.motion = R"({"type":"rotate","axis":[0,0,1],"angle_deg":60})"});
  P->quadratic_twist = true;
  EXPECT_EQ(make_vfsd_field(*P, 1.0).field().kind, FieldKind::QuadraticTwist);
}

}  // namespace
}  // namespace vfsd
