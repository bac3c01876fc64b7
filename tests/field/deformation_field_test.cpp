// Tests of field/deformation_field: docs/method.md §4e and §8 item 16 (time-dependent inner distance), plus the
// consistency of evaluate / velocity / jacobian / blend with the lower-level functions.
#include "field/deformation_field.h"
#include "field_fixtures.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "core/errors.h"
#include "field/blended_velocity.h"

namespace vfsd {
namespace {

using test::Mat;
using test::Vec;
using test::random_vec;
using test::ring;

struct Rig {
  PolygonDistance inner{ring(1.0, 3.4), 2};
  PolygonDistance outer{ring(1.0, 0.6), 2};
  BlendParams params{};
  RigidMotion rot = RigidMotion::rotation(Vec::UnitX(), std::numbers::pi / 2, Vec(0, 0, 2));
  RigidMotion tra = RigidMotion::translation(Vec(0, 0.8, 0.4), inner.barycenter());
  RigidMotion oblique = RigidMotion::rotation(Vec(1, -2, 0.5), 1.1, Vec(0.2, 0.1, 1.9));
  DeformationField drot{inner, outer, params, rot, MotionField::from_motion(rot)};
  DeformationField dtra{inner, outer, params, tra, MotionField::from_motion(tra)};
  DeformationField dobl{inner, outer, params, oblique, MotionField::from_motion(oblique)};
};

TEST(DeformationField, ConstructorValidation) {
  const Rig s;
  const MotionField f = MotionField::from_motion(s.rot);
  BlendParams p = s.params;
  p.t_inner = 0.0;
  EXPECT_THROW(DeformationField(s.inner, s.outer, p, s.rot, f), InvalidInput);
  p = s.params;
  p.t_outer = -0.1;
  EXPECT_THROW(DeformationField(s.inner, s.outer, p, s.rot, f), InvalidInput);
  p = s.params;
  p.w_inner = 0.0;
  EXPECT_THROW(DeformationField(s.inner, s.outer, p, s.rot, f), InvalidInput);
  p = s.params;
  p.w_outer = -1.0;
  EXPECT_THROW(DeformationField(s.inner, s.outer, p, s.rot, f), InvalidInput);
  EXPECT_THROW(DeformationField(s.inner, s.outer, s.params, RigidMotion::identity(), f), InvalidInput);
  EXPECT_NO_THROW(DeformationField(s.inner, s.outer, s.params, s.rot, f));
  EXPECT_EQ(s.drot.inner().points().size(), 8u);
  EXPECT_EQ(s.drot.motion().angle, s.rot.angle);
  EXPECT_EQ(s.drot.field().kind, FieldKind::Rotation);
  EXPECT_EQ(s.dtra.field().kind, FieldKind::Translation);
  EXPECT_EQ(s.drot.params().t_inner, 0.1);
}

// §8.16: d_i(T_t(x), t) = d_i⁰(x) at random x, t (1e-12 relative), with ∇d_i = R_t∇d_i⁰ and
// H = R_t H⁰ R_tᵀ; for rotations (two axes) and the translation.
TEST(DeformationField, InnerDistanceFollowsTheHandle) {
  const Rig s;
  std::mt19937_64 rng(701);
  for (const DeformationField* f : {&s.drot, &s.dtra, &s.dobl}) {
    int checked = 0;
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec x = random_vec(rng, -2, 2) + Vec(0, 0, 2.5);
      const double t = std::uniform_real_distribution<double>(0, 1)(rng);
      if (s.inner.true_distance(x) < 1e-2) continue;  // keep the conditioning ~1/l of ∇d bounded
      ++checked;
      const DistanceValue d0 = f->inner().evaluate(x, true);
      const DistanceValue dt = f->inner_distance(f->motion().apply(x, t), t, true);
      const Mat R = f->motion().rotation_at(t);
      // Round trip T_t⁻¹T_t x carries ~1e-15 absolute error; |∇d| ≤ 1 and d ≳ 1e-2: 1e-12 relative.
      EXPECT_NEAR(dt.value, d0.value, 1e-12 * d0.value);
      EXPECT_LT((dt.gradient - R * d0.gradient).norm(), 1e-12);
      EXPECT_LT((dt.hessian - R * d0.hessian * R.transpose()).norm(), 1e-12 * std::max(1.0, d0.hessian.norm()));
      // Consistency with the value-only path of the blend.
      EXPECT_NEAR(f->inner_distance(f->motion().apply(x, t), t, false).value, d0.value, 1e-12 * d0.value);
    }
    EXPECT_GT(checked, 1800);
  }
}

// Independent check of §4e: d_i(·, t) is the distance to the moved polygon T_t(b_j).
TEST(DeformationField, InnerDistanceEqualsDistanceToMovedPolygon) {
  const Rig s;
  std::mt19937_64 rng(702);
  for (const DeformationField* f : {&s.drot, &s.dtra, &s.dobl}) {
    for (double t : {0.0, 0.25, 0.5, 0.9, 1.0}) {
      std::vector<Vec> moved;
      for (const Vec& p : s.inner.points()) moved.push_back(f->motion().apply(p, t));
      const PolygonDistance poly_t(moved, 2);
      for (int trial = 0; trial < 300; ++trial) {
        const Vec x = random_vec(rng, -2.5, 2.5) + Vec(0, 0, 2.0);
        if (poly_t.true_distance(x) < 1e-2) continue;
        const DistanceValue a = f->inner_distance(x, t, true), b = poly_t.evaluate(x, true);
        // Two roundings of the points/queries (~1e-15) over d ≳ 3e-3 and |H| ≲ 300: 1e-12 relative.
        EXPECT_NEAR(a.value, b.value, 1e-12 * b.value);
        EXPECT_LT((a.gradient - b.gradient).norm(), 1e-12);
        EXPECT_LT((a.hessian - b.hessian).norm(), 1e-12 * std::max(1.0, b.hessian.norm()));
      }
    }
  }
}

// The outer distance does not move; at t = 0 the inner distance is the rest distance exactly.
TEST(DeformationField, OuterFixedAndRestAtTimeZero) {
  const Rig s;
  std::mt19937_64 rng(703);
  for (int trial = 0; trial < 300; ++trial) {
    const Vec x = random_vec(rng, -2, 2) + Vec(0, 0, 2.0);
    const double t = std::uniform_real_distribution<double>(0, 1)(rng);
    for (const DeformationField* f : {&s.drot, &s.dtra}) {
      const FieldState st = f->evaluate(x, t);
      EXPECT_EQ(st.delta_outer, s.outer.value(x) - s.params.t_outer);
      EXPECT_NEAR(f->inner_distance(x, 0.0, false).value, s.inner.value(x), 1e-15 * (1 + s.inner.value(x)));
    }
  }
}

// evaluate(), velocity(), blend() and jacobian() agree with the building blocks.
TEST(DeformationField, EvaluateConsistentWithBuildingBlocks) {
  const Rig s;
  std::mt19937_64 rng(704);
  for (const DeformationField* f : {&s.drot, &s.dtra, &s.dobl}) {
    for (int trial = 0; trial < 500; ++trial) {
      std::uniform_real_distribution<double> u(-1, 1), z(0.6, 3.4);
      const Vec x(u(rng), u(rng), z(rng));
      const double t = std::uniform_real_distribution<double>(0, 1)(rng);
      const FieldState st = f->evaluate(x, t);
      const DistanceValue di = f->inner_distance(x, t, true), dd = f->outer().evaluate(x, true);
      EXPECT_EQ(st.delta_inner, di.value - s.params.t_inner);
      EXPECT_EQ(st.delta_outer, dd.value - s.params.t_outer);
      const BlendValue b_ref = blend(di, dd, s.params, true);
      EXPECT_EQ(st.blend.b, b_ref.b);
      EXPECT_EQ(st.blend.zone, b_ref.zone);
      EXPECT_EQ(st.blend.gradient, b_ref.gradient);
      const BlendValue b_field = f->blend(x, t, true);
      EXPECT_EQ(b_field.b, b_ref.b);
      EXPECT_EQ(b_field.hessian, b_ref.hessian);
      EXPECT_EQ(f->velocity(x, t), st.velocity);
      const ScalarPair ef = evaluate_scalar_pair(f->field(), x);
      EXPECT_EQ(f->jacobian(x, t), blended_jacobian(ef, b_ref));
      // velocity == brute-force ∇p×∇q to round-off (1e-14 of |∇p||∇q|, cf. §8.11).
      const Vec gp = b_ref.b * ef.grad_e + ef.e * b_ref.gradient, gq = b_ref.b * ef.grad_f + ef.f * b_ref.gradient;
      EXPECT_LT((st.velocity - brute_force_velocity(ef, b_ref)).norm(), 1e-14 * gp.norm() * gq.norm() + 1e-300);
    }
  }
}

// The quadratic-twist field is routed through the generic form.
TEST(DeformationField, QuadraticTwistVelocity) {
  const Rig s;
  const RigidMotion tw = RigidMotion::rotation(Vec::UnitZ(), 0.8, Vec(0, 0, 2));
  const MotionField ft = MotionField::quadratic_twist(tw, 1.4);
  const DeformationField f(s.inner, s.outer, s.params, tw, ft);
  std::mt19937_64 rng(705);
  for (int trial = 0; trial < 300; ++trial) {
    std::uniform_real_distribution<double> u(-1, 1), z(0.6, 3.4);
    const Vec x(u(rng), u(rng), z(rng));
    const double t = std::uniform_real_distribution<double>(0, 1)(rng);
    const BlendValue b = f.blend(x, t, false);
    EXPECT_EQ(f.velocity(x, t), blended_velocity(evaluate_scalar_pair(ft, x), b));
  }
}

// Jacobian of the time-dependent field vs central differences of velocity(x, t) in x (h = 1e-6) at
// support points away from all end-cap planes (rest frame for the inner polygon).
TEST(DeformationField, JacobianMatchesFiniteDifferences) {
  const Rig s;
  std::mt19937_64 rng(706);
  const double h = 1e-6;
  auto clearance = [](const PolygonDistance& poly, const Vec& x) {
    double c = 1e300;
    for (const Segment& sg : poly.segments()) {
      c = std::min(c, std::abs((x - sg.p).dot(sg.s_hat)));
      c = std::min(c, std::abs((x - sg.p - sg.s).dot(sg.s_hat)));
    }
    return c;
  };
  for (const DeformationField* f : {&s.drot, &s.dtra, &s.dobl}) {
    int checked = 0;
    for (int trial = 0; trial < 5000 && checked < 300; ++trial) {
      std::uniform_real_distribution<double> u(-1, 1), z(0.6, 3.4);
      const Vec x(u(rng), u(rng), z(rng));
      if (x.head<2>().squaredNorm() > 1) continue;
      const double t = std::uniform_real_distribution<double>(0, 1)(rng);
      const FieldState st = f->evaluate(x, t);
      if (st.delta_inner < 0.05 || st.delta_outer < 0.05) continue;
      if (clearance(s.inner, f->motion().apply_inverse(x, t)) < 1e-3 || clearance(s.outer, x) < 1e-3) continue;
      ++checked;
      const Mat J = f->jacobian(x, t);
      Mat J_fd;
      for (int i = 0; i < 3; ++i) {
        Vec e = Vec::Zero();
        e[i] = h;
        J_fd.col(i) = (f->velocity(x + e, t) - f->velocity(x - e, t)) / (2 * h);
      }
      // Truncation h²|∇³v| ≲ 1e-8, round-off ε|v|/h ≲ 1e-9: 1e-6·max(1,‖J‖).
      EXPECT_LT((J - J_fd).lpNorm<Eigen::Infinity>(), 1e-6 * std::max(1.0, J.norm())) << x.transpose() << " t=" << t;
    }
    EXPECT_GE(checked, 300);
  }
}

// §4e consistency: inside the inner tube v is the rigid velocity of T_t and the moving tube is
// material: ∂_t d_i + v·∇d_i = 0 there. Central difference in t with step 1e-6 at d ≥ 0.05:
// truncation dt²·|∂_t³d| ≲ 1e-12·1e3, round-off ε·d/dt ~ 1e-10; tolerance 1e-7.
TEST(DeformationField, MovingInnerTubeIsMaterial) {
  const Rig s;
  std::mt19937_64 rng(707);
  for (const DeformationField* f : {&s.drot, &s.dtra, &s.dobl}) {
    int checked = 0;
    while (checked < 200) {
      const double a = std::uniform_real_distribution<double>(0, 2 * std::numbers::pi)(rng);
      const Vec x0 = Vec(std::cos(a), std::sin(a), 3.4) + random_vec(rng, -0.15, 0.15);
      const double d0 = s.inner.value(x0);
      if (d0 > s.params.t_inner || d0 < 0.05) continue;
      ++checked;
      const double t = std::uniform_real_distribution<double>(0.01, 0.99)(rng);
      const Vec x = f->motion().apply(x0, t);
      const double dt = 1e-6;
      const double ddt = (f->inner_distance(x, t + dt, false).value - f->inner_distance(x, t - dt, false).value) / (2 * dt);
      const DistanceValue di = f->inner_distance(x, t, false);
      EXPECT_NEAR(ddt + f->velocity(x, t).dot(di.gradient), 0.0, 1e-7);
    }
  }
}

}  // namespace
}  // namespace vfsd
