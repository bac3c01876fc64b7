// docs/method.md §8 item 31: knob/joint controls round-trip.
#include "deform/controls.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "core/errors.h"
#include "scenario/problem_builder.h"

namespace vfsd {
namespace {

void expect_round_trip(const Eigen::Vector3d& axis, double theta) {
  const Eigen::Vector3d j(0.3, -0.2, 1.1), k0(0.5, 0.7, 2.9);
  const Eigen::Vector3d a = axis.normalized();
  // Only the component of the motion that moves k0 is observable: use an axis ⟂ (k0 − j).
  const Eigen::Vector3d r0 = k0 - j;
  const Eigen::Vector3d a_perp = (a - a.dot(r0) / r0.squaredNorm() * r0).normalized();
  const Eigen::Vector3d k1 = Eigen::AngleAxisd(theta, a_perp) * r0 + j;
  const RigidMotion m = rotation_from_knob(k0, k1, j);
  ASSERT_EQ(m.kind, RigidMotion::Kind::Rotation);
  EXPECT_NEAR(m.angle, theta, 1e-12 * std::max(1.0, theta)) << "theta " << theta;
  // The axis comes from r0×r1, whose relative precision degrades like ε/sin θ near 0 and π.
  EXPECT_LT((m.axis - a_perp).norm(), 1e-12 + 1e-15 / std::sin(theta)) << "theta " << theta;
  EXPECT_LT((m.apply(k0) - k1).norm(), (1e-12 + 1e-15 / std::sin(theta)) * r0.norm());
  EXPECT_EQ(m.centre, j);
}

TEST(Controls, RotationFromKnobRecoversAxisAndAngle) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 50; ++i) expect_round_trip(Eigen::Vector3d(u(rng), u(rng), u(rng)), std::abs(u(rng)) * 3.0);
}

TEST(Controls, RotationNearZeroAndNearPiIsGuarded) {
  expect_round_trip(Eigen::Vector3d(1, 0, 0), 1e-6);
  expect_round_trip(Eigen::Vector3d(0, 1, 0), M_PI - 1e-6);
  // Knob not moved: identity, no NaN axis.
  const Eigen::Vector3d j(0, 0, 0), k0(1, 0, 0);
  EXPECT_TRUE(rotation_from_knob(k0, k0, j).is_identity());
  EXPECT_TRUE(rotation_from_knob(k0, 3.0 * k0, j).is_identity());  // radial drag: projected to the sphere
}

TEST(Controls, AntiparallelDragAndDegenerateJointAreRefused) {
  const Eigen::Vector3d j(0, 0, 0), k0(1, 0, 0);
  EXPECT_THROW(rotation_from_knob(k0, -k0, j), InvalidInput);
  EXPECT_THROW(rotation_from_knob(j, k0, j), InvalidInput);
  EXPECT_THROW(rotation_from_knob(k0, j, j), InvalidInput);
  EXPECT_THROW(twist_from_knob(j, j, 1.0), InvalidInput);
}

TEST(Controls, TranslationFromKnobUsesInnerBarycentre) {
  Scenario s;
  s.name = "t";
  s.inner.points = {{0, 0, 1}, {2, 0, 1}, {2, 2, 1}, {0, 2, 1}};
  s.outer.points = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  s.knob = Eigen::Vector3d(1, 1, 2);
  s.motion.type = MotionType::Translate;
  s.motion.knob_to = Eigen::Vector3d(1.5, 1, 2.25);
  const RigidMotion m = scenario_motion(s);
  ASSERT_EQ(m.kind, RigidMotion::Kind::Translation);
  EXPECT_EQ(m.offset, Eigen::Vector3d(0.5, 0, 0.25));
  EXPECT_EQ(m.centre, Eigen::Vector3d(1, 1, 1));
}

TEST(Controls, TwistAxisRunsFromJointToKnob) {
  const RigidMotion m = twist_from_knob(Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(0, 0, 2), 0.5);
  EXPECT_LT((m.axis - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_EQ(m.centre, Eigen::Vector3d(0, 0, 2));
  EXPECT_DOUBLE_EQ(m.angle, 0.5);
}

}  // namespace
}  // namespace vfsd
