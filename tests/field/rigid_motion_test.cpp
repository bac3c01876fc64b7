// Tests of field/rigid_motion: docs/method.md §4e (T_t), round trips, scaling, validation.
#include "field/rigid_motion.h"
#include "field_fixtures.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "core/errors.h"

namespace vfsd {
namespace {

using test::Mat;
using test::Vec;
using test::random_vec;
using test::ring;

// Rodrigues' formula, written independently of Eigen::AngleAxis.
Vec rodrigues(const Vec& a, double angle, const Vec& y) {
  return std::cos(angle) * y + std::sin(angle) * a.cross(y) + (1 - std::cos(angle)) * a.dot(y) * a;
}

TEST(RigidMotion, FactoryValidation) {
  const Vec c(0, 0, 2);
  EXPECT_THROW(RigidMotion::rotation(Vec::Zero(), 1.0, c), InvalidInput);
  EXPECT_THROW(RigidMotion::rotation(Vec(std::nan(""), 0, 1), 1.0, c), InvalidInput);
  EXPECT_THROW(RigidMotion::rotation(Vec(std::numeric_limits<double>::infinity(), 0, 0), 1.0, c), InvalidInput);
  EXPECT_THROW(RigidMotion::rotation(Vec::UnitX(), std::nan(""), c), InvalidInput);
  EXPECT_THROW(RigidMotion::rotation(Vec::UnitX(), 1.0, Vec(0, std::nan(""), 0)), InvalidInput);
  EXPECT_THROW(RigidMotion::translation(Vec(0, std::nan(""), 0), c), InvalidInput);
  EXPECT_THROW(RigidMotion::translation(Vec(0, 1, 0), Vec(std::numeric_limits<double>::infinity(), 0, 0)), InvalidInput);
}

TEST(RigidMotion, KindsAndNormalisation) {
  const RigidMotion r = RigidMotion::rotation(Vec(3, 0, 4), 0.7, Vec(1, 2, 3));
  EXPECT_EQ(r.kind, RigidMotion::Kind::Rotation);
  EXPECT_FALSE(r.is_identity());
  EXPECT_NEAR((r.axis - Vec(0.6, 0, 0.8)).norm(), 0.0, 3e-16);  // normalised axis, to rounding
  EXPECT_EQ(r.angle, 0.7);
  EXPECT_EQ(r.centre, Vec(1, 2, 3));
  EXPECT_TRUE(RigidMotion::rotation(Vec::UnitX(), 0.0, Vec::Zero()).is_identity());
  EXPECT_TRUE(RigidMotion::translation(Vec::Zero(), Vec(1, 1, 1)).is_identity());
  const RigidMotion t = RigidMotion::translation(Vec(0, 0.8, 0.4), Vec(0, 0, 3.4));
  EXPECT_EQ(t.kind, RigidMotion::Kind::Translation);
  EXPECT_EQ(t.offset, Vec(0, 0.8, 0.4));
  EXPECT_TRUE(RigidMotion::identity().is_identity());
  // Identity maps and rotation_at.
  const Vec x(0.3, -0.2, 5.0);
  EXPECT_EQ(RigidMotion::identity().apply(x, 0.4), x);
  EXPECT_EQ(RigidMotion::identity().apply_inverse(x, 0.4), x);
  EXPECT_EQ(t.rotation_at(0.5), Mat::Identity());
  EXPECT_EQ(RigidMotion::identity().rotation_at(0.5), Mat::Identity());
}

// T_t is the rotation R(â, tθ) about c, resp. x + tD.
TEST(RigidMotion, ApplyMatchesClosedForms) {
  std::mt19937_64 rng(401);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec axis = random_vec(rng, -1, 1);
    const double angle = std::uniform_real_distribution<double>(-3, 3)(rng);
    const Vec c = random_vec(rng, -2, 2);
    const RigidMotion r = RigidMotion::rotation(axis, angle, c);
    const Vec D = random_vec(rng, -1, 1);
    const RigidMotion tr = RigidMotion::translation(D, c);
    const Vec x = random_vec(rng, -3, 3);
    const double t = std::uniform_real_distribution<double>(0, 1)(rng);
    // 1e-14 absolute on coordinates of size ≤ ~6: a few ulps of two formulations of one rotation.
    EXPECT_LT((r.apply(x, t) - (rodrigues(axis.normalized(), t * angle, x - c) + c)).norm(), 1e-14);
    EXPECT_LT((tr.apply(x, t) - (x + t * D)).norm(), 1e-15);
    // R_t is a proper rotation about â: orthonormal, det 1, fixes the axis.
    const Mat R = r.rotation_at(t);
    EXPECT_LT((R.transpose() * R - Mat::Identity()).norm(), 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    EXPECT_LT((R * r.axis - r.axis).norm(), 1e-15);
    // Default t = 1 is the full motion; T_0 = identity.
    EXPECT_EQ(r.apply(x), r.apply(x, 1.0));
    EXPECT_LT((r.apply(x, 0.0) - x).norm(), 1e-15);
    EXPECT_EQ(tr.apply(x, 0.0), x);
  }
  // A concrete one: 90° about x through (0,0,2) takes (0,0,3) to (0,−1,2).
  const RigidMotion bend = RigidMotion::rotation(Vec::UnitX(), std::numbers::pi / 2, Vec(0, 0, 2));
  EXPECT_LT((bend.apply(Vec(0, 0, 3)) - Vec(0, -1, 2)).norm(), 1e-15);
  EXPECT_LT((bend.apply(Vec(0, 0, 3), 0.5) - Vec(0, -std::sqrt(0.5), 2 + std::sqrt(0.5))).norm(), 1e-15);
}

// apply_inverse ∘ apply = identity and apply ∘ apply_inverse = identity, at any t.
TEST(RigidMotion, ApplyInverseRoundTrip) {
  std::mt19937_64 rng(402);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec c = random_vec(rng, -2, 2);
    const RigidMotion r = RigidMotion::rotation(random_vec(rng, -1, 1), std::uniform_real_distribution<double>(-4, 4)(rng), c);
    const RigidMotion tr = RigidMotion::translation(random_vec(rng, -2, 2), c);
    const Vec x = random_vec(rng, -3, 3);
    const double t = std::uniform_real_distribution<double>(-0.5, 1.5)(rng);
    // 1e-14 absolute: two matrix-vector products on coordinates of size ≤ ~8.
    for (const RigidMotion& m : {r, tr}) {
      EXPECT_LT((m.apply_inverse(m.apply(x, t), t) - x).norm(), 1e-14);
      EXPECT_LT((m.apply(m.apply_inverse(x, t), t) - x).norm(), 1e-14);
    }
  }
}

// scaled(λ) is the motion with angle λθ (offset λD): its T_1 is T_λ and, more generally, its T_t is
// T_{λt}; scaled(0) is the identity.
TEST(RigidMotion, ScaledGivesTlambda) {
  std::mt19937_64 rng(403);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec c = random_vec(rng, -2, 2);
    const RigidMotion r = RigidMotion::rotation(random_vec(rng, -1, 1), std::uniform_real_distribution<double>(-3, 3)(rng), c);
    const RigidMotion tr = RigidMotion::translation(random_vec(rng, -2, 2), c);
    const double lambda = std::uniform_real_distribution<double>(0.05, 1.5)(rng);
    const double t = std::uniform_real_distribution<double>(0, 1)(rng);
    const Vec x = random_vec(rng, -3, 3);
    for (const RigidMotion& m : {r, tr}) {
      const RigidMotion s = m.scaled(lambda);
      EXPECT_EQ(s.kind, m.kind);
      EXPECT_EQ(s.centre, m.centre);
      EXPECT_EQ(s.axis, m.axis);
      // λθ·1 vs θ·λ: one rounding of the angle or offset; 1e-14 on coordinates of size ≤ ~8.
      EXPECT_LT((s.apply(x, 1.0) - m.apply(x, lambda)).norm(), 1e-14);
      EXPECT_LT((s.apply(x, t) - m.apply(x, lambda * t)).norm(), 1e-14);
      EXPECT_TRUE(m.scaled(0.0).is_identity());
      EXPECT_EQ(m.scaled(0.0).apply(x), x);
    }
  }
}

// T_t is a one-parameter group: T_s ∘ T_t = T_{s+t} and T_t⁻¹ = T_{−t} (same axis and centre).
TEST(RigidMotion, OneParameterGroup) {
  std::mt19937_64 rng(404);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec c = random_vec(rng, -2, 2);
    const RigidMotion r = RigidMotion::rotation(random_vec(rng, -1, 1), 1.3, c);
    const RigidMotion tr = RigidMotion::translation(random_vec(rng, -2, 2), c);
    const Vec x = random_vec(rng, -3, 3);
    const double s = std::uniform_real_distribution<double>(0, 1)(rng), t = std::uniform_real_distribution<double>(0, 1)(rng);
    for (const RigidMotion& m : {r, tr}) {
      EXPECT_LT((m.apply(m.apply(x, t), s) - m.apply(x, s + t)).norm(), 1e-14);
      EXPECT_LT((m.apply_inverse(x, t) - m.apply(x, -t)).norm(), 1e-14);
    }
  }
}

}  // namespace
}  // namespace vfsd
