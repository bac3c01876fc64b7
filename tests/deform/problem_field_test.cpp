// The VFSD field of a problem (one construction for the deformer, the space map and the reference error).
#include "deform/problem_field.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "deform/integrator.h"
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

TEST(ProblemField, MotionFieldIsTheOneOfTheField) {
  auto P = test::cylinder_problem({.motion = R"({"type":"twist","angle_deg":60,"field":"quadratic"})"});
  const RigidMotion motion = P->motion.scaled(0.5);
  const MotionField mf = make_motion_field(*P, motion);
  const DeformationField field = make_vfsd_field(*P, 0.5);
  EXPECT_EQ(mf.kind, field.field().kind);
  EXPECT_EQ(mf.magnitude, field.field().magnitude);
  EXPECT_EQ(mf.centre, field.field().centre);
  EXPECT_EQ(mf.direction, field.field().direction);
}

// docs/method.md §4d: the twist normalisation. Inside the inner tube b ≡ 1 and the field is the bare twist; a point
// of the inner polygon (all at the axial coordinate s_h the quadratic twist is normalised at) follows the
// moving polygon and turns by exactly the motion's angle, for the quadratic twist field and the rotation
// field alike. RK4 with 400 steps on a 60° turn of radius 1 is exact to about 1e-13; tolerance 1e-10.
TEST(ProblemField, TwistTurnsTheHandleByExactlyTheAngle) {
  constexpr double kAngle = 60.0 * std::numbers::pi / 180.0, kTolerance = 1e-10;
  for (const bool quadratic : {true, false}) {
    const char* motion_json = quadratic ? R"({"type":"twist","angle_deg":60,"field":"quadratic"})"
                                        : R"({"type":"twist","angle_deg":60})";
    const auto P = test::cylinder_problem({.motion = motion_json});
    ASSERT_EQ(P->quadratic_twist, quadratic);
    const DeformationField field = make_vfsd_field(*P, 1.0);
    EXPECT_EQ(field.field().kind, quadratic ? FieldKind::QuadraticTwist : FieldKind::Rotation);
    const RigidMotion& motion = field.motion();
    ASSERT_NEAR(std::abs(motion.angle), kAngle, 1e-15);
    const auto v = [&field](const Eigen::Vector3d& x, double t) { return field.velocity(x, t); };
    const auto radial = [&motion](const Eigen::Vector3d& x) {
      const Eigen::Vector3d y = x - motion.centre;
      return (y - motion.axis.dot(y) * motion.axis).eval();
    };
    for (const Eigen::Vector3d& x0 : P->boundaries.inner.points()) {
      EXPECT_EQ(field.evaluate(x0, 0.0).blend.b, 1.0);
      const Eigen::Vector3d x1 = integrate_rk4(v, x0, 0.0, 1.0, 400);
      EXPECT_EQ(field.evaluate(x1, 1.0).blend.b, 1.0) << "left the moving inner tube";
      EXPECT_LT((x1 - motion.apply(x0)).norm(), kTolerance) << (quadratic ? "quadratic" : "rotation");
      const Eigen::Vector3d r0 = radial(x0), r1 = radial(x1);
      const double turned = std::atan2(motion.axis.dot(r0.cross(r1)), r0.dot(r1));
      EXPECT_NEAR(turned, motion.angle, kTolerance) << (quadratic ? "quadratic" : "rotation");
    }
  }
}

}  // namespace
}  // namespace vfsd
