// Tests of field/motion_fields: docs/method.md §4d (simple fields, normalisation, twist) and §4e (invariance of
// e, f under T_t).
#include "field/motion_fields.h"
#include "field_fixtures.h"

#include <gtest/gtest.h>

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

const Vec kJoint(0, 0, 2);
const Vec kD(0, 0.8, 0.4);
const Vec kInnerCentre(0, 0, 3.4);

RigidMotion bend90() { return RigidMotion::rotation(Vec::UnitX(), std::numbers::pi / 2, kJoint); }
RigidMotion shift() { return RigidMotion::translation(kD, kInnerCentre); }

TEST(MotionFields, FromMotionRotation) {
  const MotionField f = MotionField::from_motion(bend90());
  EXPECT_EQ(f.kind, FieldKind::Rotation);
  EXPECT_EQ(f.centre, kJoint);
  EXPECT_EQ(f.direction, Vec::UnitX());
  EXPECT_EQ(f.magnitude, std::numbers::pi / 2);
}

TEST(MotionFields, FromMotionTranslationFrame) {
  std::mt19937_64 rng(501);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec D = trial == 0 ? kD : random_vec(rng, -2, 2);
    const MotionField f = MotionField::from_motion(RigidMotion::translation(D, Vec(1, 2, 3)));
    EXPECT_EQ(f.kind, FieldKind::Translation);
    EXPECT_EQ(f.centre, Vec(1, 2, 3));
    // L = |D|, d̂ = D/L, û ⟂ d̂ unit, ŵ = d̂ × û, so û × ŵ = d̂ (right-handed frame): rounding only.
    EXPECT_NEAR(f.magnitude, D.norm(), 1e-15 * D.norm());
    EXPECT_LT((f.direction - D.normalized()).norm(), 1e-15);
    EXPECT_NEAR(f.u.norm(), 1.0, 1e-15);
    EXPECT_NEAR(f.u.dot(f.direction), 0.0, 1e-15);
    EXPECT_NEAR(f.w.norm(), 1.0, 1e-15);
    EXPECT_LT((f.u.cross(f.w) - f.direction).norm(), 1e-15);
  }
}

// e, f, ∇e, ∇f, H_e, H_f against central differences (all are polynomials of degree ≤ 2).
TEST(MotionFields, ScalarPairDerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(502);
  const std::vector<MotionField> fields = {MotionField::from_motion(bend90()), MotionField::from_motion(shift()),
                                           MotionField::quadratic_twist(bend90(), 1.4)};
  const double h = 1e-5;
  for (const MotionField& f : fields) {
    for (int trial = 0; trial < 100; ++trial) {
      const Vec x = random_vec(rng, -2, 4);
      const ScalarPair p = evaluate_scalar_pair(f, x);
      Vec ge, gf;
      Mat He, Hf;
      for (int i = 0; i < 3; ++i) {
        Vec e = Vec::Zero();
        e[i] = h;
        const ScalarPair a = evaluate_scalar_pair(f, x + e), b = evaluate_scalar_pair(f, x - e);
        ge[i] = (a.e - b.e) / (2 * h);
        gf[i] = (a.f - b.f) / (2 * h);
        He.col(i) = (a.grad_e - b.grad_e) / (2 * h);
        Hf.col(i) = (a.grad_f - b.grad_f) / (2 * h);
      }
      // Quadratics: central differences are exact up to round-off ε·|f|/h ~ 1e-10 (|f| ≲ 40).
      EXPECT_LT((ge - p.grad_e).norm(), 1e-9);
      EXPECT_LT((gf - p.grad_f).norm(), 1e-9);
      EXPECT_LT((He - p.hess_e).norm(), 1e-9);
      EXPECT_LT((Hf - p.hess_f).norm(), 1e-9);
    }
  }
}

// Speed normalisation: ∇e×∇f = D for translation and θ â×y for rotation (docs/method.md §4d), and the raw
// Eq. 3 pair e = â·y, f = |â×y|² (i.e. magnitude 2 here) spins at 2 rad per unit time.
TEST(MotionFields, InnerVelocityNormalisation) {
  std::mt19937_64 rng(503);
  const MotionField rot = MotionField::from_motion(bend90());
  const MotionField tra = MotionField::from_motion(shift());
  MotionField raw = rot;
  raw.magnitude = 2.0;  // e = (2/2) â·y = â·y: the unnormalised Eq. 3
  for (int trial = 0; trial < 200; ++trial) {
    const Vec x = random_vec(rng, -2, 4);
    const Vec y = x - kJoint;
    const ScalarPair pr = evaluate_scalar_pair(rot, x);
    // 1e-14 relative to |θ||y|: a cross product of exactly formed gradients.
    EXPECT_LT((pr.grad_e.cross(pr.grad_f) - rot.magnitude * Vec::UnitX().cross(y)).norm(), 1e-14 * (1 + y.norm()));
    // e = (θ/2) s and f = |y⊥|² = |â×y|².
    EXPECT_NEAR(pr.e, 0.5 * rot.magnitude * y.x(), 1e-15 * (1 + y.norm()));
    EXPECT_NEAR(pr.f, Vec::UnitX().cross(y).squaredNorm(), 1e-14 * (1 + y.squaredNorm()));
    const ScalarPair pt = evaluate_scalar_pair(tra, x);
    EXPECT_LT((pt.grad_e.cross(pt.grad_f) - kD).norm(), 1e-15);
    const ScalarPair pw = evaluate_scalar_pair(raw, x);
    const Vec v_raw = pw.grad_e.cross(pw.grad_f);
    EXPECT_LT((v_raw - 2.0 * Vec::UnitX().cross(y)).norm(), 1e-14 * (1 + y.norm()));
    // Angular speed about â of the raw field: |v|/|y⊥| = 2 rad/unit time.
    const Vec yp(0, y.y(), y.z());
    if (yp.norm() > 0.1) {
      EXPECT_NEAR(v_raw.norm() / yp.norm(), 2.0, 1e-14);
    }
  }
}

// Integrating the normalised inner field ∇e×∇f over t ∈ [0,1] reaches exactly T_1 (here RK4 with 1000
// steps: global error ≈ n·(θ/n)⁵/120·|y| ≈ 1e-12 for θ = 2.5, so 1e-10).
TEST(MotionFields, UnitTimeIntegrationReachesMotion) {
  for (const RigidMotion& m : {bend90(), shift(), RigidMotion::rotation(Vec(1, 2, -1), 2.5, Vec(0.3, 0, 1))}) {
    const MotionField f = MotionField::from_motion(m);
    auto v = [&](const Vec& x) {
      const ScalarPair p = evaluate_scalar_pair(f, x);
      return Vec(p.grad_e.cross(p.grad_f));
    };
    const Vec x0(0.4, -0.7, 2.9);
    Vec x = x0;
    const int n = 1000;
    const double dt = 1.0 / n;
    for (int i = 0; i < n; ++i) {
      const Vec k1 = v(x), k2 = v(x + 0.5 * dt * k1), k3 = v(x + 0.5 * dt * k2), k4 = v(x + dt * k3);
      x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    EXPECT_LT((x - m.apply(x0, 1.0)).norm(), 1e-10);
  }
}

// Quadratic twist: β = Θ/(4 s_h) and ∇e×∇f = 4βs â×y, so the plane s = s_h turns at angular speed Θ.
TEST(MotionFields, QuadraticTwist) {
  std::mt19937_64 rng(504);
  const double Theta = 0.9, s_h = 1.4;
  const RigidMotion twist = RigidMotion::rotation(Vec(0, 0, 1), Theta, kJoint);
  const MotionField f = MotionField::quadratic_twist(twist, s_h);
  EXPECT_EQ(f.kind, FieldKind::QuadraticTwist);
  EXPECT_EQ(f.centre, kJoint);
  EXPECT_EQ(f.direction, Vec::UnitZ());
  EXPECT_NEAR(f.magnitude, Theta / (4 * s_h), 1e-17);
  const double beta = f.magnitude;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec x = random_vec(rng, -2, 4);
    const Vec y = x - kJoint;
    const double s = y.z();
    const ScalarPair p = evaluate_scalar_pair(f, x);
    EXPECT_NEAR(p.e, beta * s * s, 1e-15 * (1 + s * s));
    EXPECT_NEAR(p.f, y.head<2>().squaredNorm(), 1e-14 * (1 + y.squaredNorm()));
    EXPECT_LT((p.grad_e.cross(p.grad_f) - 4 * beta * s * Vec::UnitZ().cross(y)).norm(), 1e-14 * (1 + y.squaredNorm()));
  }
  // At the handle's plane s = s_h: angular speed exactly Θ.
  const Vec xh = kJoint + Vec(0.6, -0.3, s_h);
  const ScalarPair ph = evaluate_scalar_pair(f, xh);
  EXPECT_NEAR(ph.grad_e.cross(ph.grad_f).norm() / Vec(0.6, -0.3, 0).norm(), Theta, 1e-14);
  // Invalid: not a rotation, or s_h = 0.
  EXPECT_THROW(MotionField::quadratic_twist(shift(), s_h), InvalidInput);
  EXPECT_THROW(MotionField::quadratic_twist(twist, 0.0), InvalidInput);
}

// with_u re-chooses û about d̂: still an orthonormal right-handed frame, same ∇e×∇f = D.
TEST(MotionFields, WithUKeepsTranslation) {
  std::mt19937_64 rng(505);
  const MotionField f = MotionField::from_motion(shift());
  for (int trial = 0; trial < 100; ++trial) {
    const MotionField g = f.with_u(random_vec(rng, -1, 1));
    EXPECT_EQ(g.direction, f.direction);
    EXPECT_EQ(g.magnitude, f.magnitude);
    // Projecting a random vector onto d̂⊥ and normalising: error ε|u_new|/|u_new⊥|, a few 1e-16 for
    // these draws; 1e-14.
    EXPECT_NEAR(g.u.norm(), 1.0, 1e-14);
    EXPECT_NEAR(g.u.dot(g.direction), 0.0, 1e-14);
    EXPECT_LT((g.u.cross(g.w) - g.direction).norm(), 1e-14);
    const ScalarPair p = evaluate_scalar_pair(g, random_vec(rng, -2, 4));
    EXPECT_LT((p.grad_e.cross(p.grad_f) - kD).norm(), 1e-15);
  }
}

// docs/method.md §4e: e and f are invariant under T_t (rotation about â through c; translation along D ⟂ û, ŵ),
// which is why only b depends on time.
TEST(MotionFields, ScalarPairInvariantUnderMotion) {
  std::mt19937_64 rng(506);
  const RigidMotion twist = RigidMotion::rotation(Vec(0, 0, 1), 0.9, kJoint);
  const std::vector<std::pair<RigidMotion, MotionField>> cases = {
      {bend90(), MotionField::from_motion(bend90())},
      {shift(), MotionField::from_motion(shift())},
      {twist, MotionField::quadratic_twist(twist, 1.4)}};
  for (const auto& [m, f] : cases) {
    for (int trial = 0; trial < 200; ++trial) {
      const Vec x = random_vec(rng, -2, 4);
      const double t = std::uniform_real_distribution<double>(0, 1)(rng);
      const ScalarPair a = evaluate_scalar_pair(f, x), b = evaluate_scalar_pair(f, m.apply(x, t));
      // Rounding of T_t(x) (ε|x|) through |∇e|, |∇f| ≲ 10: 1e-13.
      EXPECT_NEAR(a.e, b.e, 1e-13);
      EXPECT_NEAR(a.f, b.f, 1e-13);
    }
  }
}

}  // namespace
}  // namespace vfsd
