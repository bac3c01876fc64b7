// Tests of field/blended_velocity: docs/method.md §4d and §8 items 11–15, on the reference cylinder set-up:
// radius-1 octagon rings at z = 3.4 (inner) and z = 0.6 (outer), t_i = t_o = 0.1, joint (0,0,2),
// rotation by 90° about x, translation D = (0, 0.8, 0.4) about the inner barycentre.
#include "field/blended_velocity.h"
#include "field_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>
#include <numbers>
#include <random>
#include <vector>

#include "core/statistics.h"
#include "field/deformation_field.h"

namespace vfsd {
namespace {

using test::Mat;
using test::Vec;
using test::random_vec;
using test::ring;

Mat skew(const Vec& a) {
  Mat S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

struct Rig {
  PolygonDistance inner{ring(1.0, 3.4), 2};
  PolygonDistance outer{ring(1.0, 0.6), 2};
  BlendParams params{};
  RigidMotion rot = RigidMotion::rotation(Vec::UnitX(), std::numbers::pi / 2, Vec(0, 0, 2));
  RigidMotion tra = RigidMotion::translation(Vec(0, 0.8, 0.4), inner.barycenter());
  RigidMotion twist_motion = RigidMotion::rotation(Vec::UnitZ(), 0.8, Vec(0, 0, 2));
  MotionField frot = MotionField::from_motion(rot);
  MotionField ftra = MotionField::from_motion(tra);
  MotionField ftwist = MotionField::quadratic_twist(twist_motion, 1.4);
  DeformationField drot{inner, outer, params, rot, frot};
  DeformationField dtra{inner, outer, params, tra, ftra};
  DeformationField dtwist{inner, outer, params, twist_motion, ftwist};
};

struct Sample {
  Vec x;
  double t;
};

// Support points on/inside the cylinder between the rings with δ_i(x,t) > 0.05 and δ_o > 0.05.
std::vector<Sample> support_samples(const DeformationField& field, int count, unsigned seed, bool random_time = true) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), z(0.6, 3.4), ut(0, 1);
  std::vector<Sample> out;
  while (static_cast<int>(out.size()) < count) {
    const Vec x(u(rng), u(rng), z(rng));
    if (x.head<2>().squaredNorm() > 1.0) continue;
    const double t = random_time ? ut(rng) : 0.0;
    const FieldState s = field.evaluate(x, t);
    if (s.delta_inner > 0.05 && s.delta_outer > 0.05) out.push_back({x, t});
  }
  return out;
}

// Natural scale of v = ∇p×∇q: |∇p||∇q| (the cross product's round-off is ε times this).
double cross_scale(const ScalarPair& ef, const BlendValue& b) {
  const Vec gp = b.b * ef.grad_e + ef.e * b.gradient;
  const Vec gq = b.b * ef.grad_f + ef.f * b.gradient;
  return gp.norm() * gq.norm();
}

Vec rigid_velocity(const Rig& s, const DeformationField& f, const Vec& x) {
  if (&f == &s.dtra) return s.tra.offset;
  return s.rot.angle * s.rot.axis.cross(x - s.rot.centre);
}
Mat rigid_jacobian(const Rig& s, const DeformationField& f) {
  if (&f == &s.dtra) return Mat::Zero();
  return s.rot.angle * skew(s.rot.axis);
}

std::string sci(double v) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(3) << v;
  return os.str();
}
std::string kind_name(const DeformationField& f) {
  switch (f.field().kind) {
    case FieldKind::Rotation: return "rotation";
    case FieldKind::Translation: return "translation";
    case FieldKind::QuadraticTwist: return "twist";
  }
  return "?";
}

/// The project's percentile (core/statistics.h); every sample here is finite.
double quantile(const std::vector<double>& v, double p) { return percentile(v, p).value(); }

// §8.11: the closed forms equal the brute-force ∇p×∇q to 1e-14 relative (to |∇p||∇q|), and so does
// the generic expanded form, for rotation, translation and the quadratic twist.
TEST(VectorField, ClosedFormsEqualBruteForce) {
  const Rig s;
  for (const DeformationField* f : {&s.drot, &s.dtra, &s.dtwist}) {
    double worst = 0;
    for (const Sample& p : support_samples(*f, 2000, 601)) {
      const BlendValue b = f->blend(p.x, p.t, false);
      const ScalarPair ef = evaluate_scalar_pair(f->field(), p.x);
      const Vec brute = brute_force_velocity(ef, b);
      const double scale = cross_scale(ef, b);
      ASSERT_GT(scale, 0.0);
      const Vec generic = blended_velocity(ef, b);
      worst = std::max(worst, (generic - brute).norm() / scale);
      EXPECT_LT((generic - brute).norm(), 1e-14 * scale);
      if (f->field().kind == FieldKind::Rotation) {
        const Vec closed = rotation_velocity(f->field(), p.x, b.b, b.gradient);
        worst = std::max(worst, (closed - brute).norm() / scale);
        EXPECT_LT((closed - brute).norm(), 1e-14 * scale) << p.x.transpose() << " t=" << p.t;
      } else if (f->field().kind == FieldKind::Translation) {
        const Vec closed = translation_velocity(f->field(), p.x, b.b, b.gradient);
        worst = std::max(worst, (closed - brute).norm() / scale);
        EXPECT_LT((closed - brute).norm(), 1e-14 * scale) << p.x.transpose() << " t=" << p.t;
      }
      // DeformationField::velocity dispatches to the same closed forms.
      EXPECT_LT((f->velocity(p.x, p.t) - brute).norm(), 1e-14 * scale);
    }
    RecordProperty(kind_name(*f) + "_worst_relative_error", sci(worst));
  }
}

// §8.15: the translation field does not depend on the choice of û about d̂: two random û give the
// same v through the generic form (1e-14 relative to |∇p||∇q|), and both equal the closed form.
TEST(VectorField, TranslationIndependentOfU) {
  const Rig s;
  std::mt19937_64 rng(602);
  std::normal_distribution<double> n(0, 1);
  for (const Sample& p : support_samples(s.dtra, 1000, 603)) {
    const MotionField f1 = s.ftra.with_u(Vec(n(rng), n(rng), n(rng)));
    const MotionField f2 = s.ftra.with_u(Vec(n(rng), n(rng), n(rng)));
    const BlendValue b = s.dtra.blend(p.x, p.t, false);
    const ScalarPair e1 = evaluate_scalar_pair(f1, p.x), e2 = evaluate_scalar_pair(f2, p.x);
    const double scale = std::max(cross_scale(e1, b), cross_scale(e2, b));
    const Vec v1 = blended_velocity(e1, b), v2 = blended_velocity(e2, b);
    EXPECT_LT((v1 - v2).norm(), 1e-14 * scale);
    EXPECT_LT((brute_force_velocity(e1, b) - brute_force_velocity(e2, b)).norm(), 1e-14 * scale);
    EXPECT_LT((v1 - translation_velocity(s.ftra, p.x, b.b, b.gradient)).norm(), 1e-14 * scale);
  }
}

// §8.12 (analytic): tr J_v = 0 up to round-off, < 1e-12·‖J_v‖.
TEST(VectorField, AnalyticTraceVanishes) {
  const Rig s;
  for (const DeformationField* f : {&s.drot, &s.dtra, &s.dtwist}) {
    for (const Sample& p : support_samples(*f, 2000, 604)) {
      const Mat J = f->jacobian(p.x, p.t);
      EXPECT_LT(std::abs(J.trace()), 1e-12 * J.norm()) << p.x.transpose() << " t=" << p.t;
    }
  }
}

// §8.12 (finite differences): div v by central differences (h = 1e-5) at ≥ 2000 random support points;
// the 99.9th percentile is < 1e-6·max‖J_v‖ (percentiles because v is only C0 across end-cap planes).
// Also J_v equals the finite-difference Jacobian of the closed-form v: median relative error tiny,
// 99th percentile < 1e-5.
TEST(VectorField, FiniteDifferenceDivergenceAndJacobian) {
  const Rig s;
  const double h = 1e-5;  // scale of the model is 1
  for (const DeformationField* f : {&s.drot, &s.dtra, &s.dtwist}) {
    const auto samples = support_samples(*f, 2500, 605);
    std::vector<double> div, rel;
    double max_J = 0;
    for (const Sample& p : samples) {
      const Mat J = f->jacobian(p.x, p.t);
      max_J = std::max(max_J, J.norm());
      Mat J_fd;
      for (int i = 0; i < 3; ++i) {
        Vec e = Vec::Zero();
        e[i] = h;
        J_fd.col(i) = (f->velocity(p.x + e, p.t) - f->velocity(p.x - e, p.t)) / (2 * h);
      }
      div.push_back(std::abs(J_fd.trace()));
      rel.push_back((J_fd - J).norm() / J.norm());
    }
    const double div999 = quantile(div, 0.999), med = quantile(rel, 0.5), rel99 = quantile(rel, 0.99);
    RecordProperty(kind_name(*f) + "_div_p999_over_maxJ", sci(div999 / max_J));
    RecordProperty(kind_name(*f) + "_max_J", sci(max_J));
    RecordProperty(kind_name(*f) + "_jac_rel_median", sci(med));
    RecordProperty(kind_name(*f) + "_jac_rel_p99", sci(rel99));
    EXPECT_LT(div999, 1e-6 * max_J) << "kind " << static_cast<int>(f->field().kind);
    // Truncation h²|∇³v|/6 relative to ‖J‖ is ~1e-9 at typical points; 1e-7 as "small".
    EXPECT_LT(med, 1e-7) << "kind " << static_cast<int>(f->field().kind);
    EXPECT_LT(rel99, 1e-5) << "kind " << static_cast<int>(f->field().kind);
  }
}

// Points with δ_i(x,t) ≤ 0: rest points near the inner ring mapped by T_t.
std::vector<Sample> inner_tube_samples(const Rig& s, const RigidMotion& m, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.12, 0.12), ut(0, 1), ua(0, 2 * std::numbers::pi);
  std::vector<Sample> out;
  while (static_cast<int>(out.size()) < count) {
    const double a = ua(rng);
    const Vec x0 = Vec(std::cos(a), std::sin(a), 3.4) + Vec(u(rng), u(rng), u(rng));
    if (s.inner.value(x0) > s.params.t_inner) continue;
    const double t = ut(rng);
    out.push_back({m.apply(x0, t), t});
  }
  return out;
}

// §8.13: v is exactly the rigid velocity for δ_i ≤ 0 (rotation θ â×(x−c); translation D), with
// J_v = θ[â]× (resp. 0); v = 0 and J_v = 0 exactly for δ_o ≤ 0.
TEST(VectorField, RigidInsideInnerTubeZeroInsideOuterTube) {
  const Rig s;
  for (const Sample& p : inner_tube_samples(s, s.rot, 500, 606)) {
    const FieldState st = s.drot.evaluate(p.x, p.t);
    ASSERT_LE(st.delta_inner, 0.0);
    EXPECT_EQ(st.blend.zone, BlendZone::InnerTube);
    const Vec rigid = s.rot.angle * s.rot.axis.cross(p.x - s.rot.centre);
    // b = 1 and ∇b = 0 exactly: θ(1·â×y + 0) is bit-identical to θ â×y.
    EXPECT_EQ(st.velocity, rigid);
    // J = [θ/2 â]× 2(I − ââᵀ) = θ[â]×: products of exactly representable factors, 1e-15.
    EXPECT_LT((s.drot.jacobian(p.x, p.t) - s.rot.angle * skew(s.rot.axis)).norm(), 1e-15);
  }
  for (const Sample& p : inner_tube_samples(s, s.tra, 500, 607)) {
    const FieldState st = s.dtra.evaluate(p.x, p.t);
    ASSERT_LE(st.delta_inner, 0.0);
    // L·(D/L) vs D: one rounding each way, ≤ 2 ulps of |D|.
    EXPECT_LT((st.velocity - s.tra.offset).lpNorm<Eigen::Infinity>(), 4.5e-16 * s.tra.offset.norm());
    EXPECT_EQ(s.dtra.jacobian(p.x, p.t), Mat::Zero());
  }
  // Inside the outer tube (fixed over time).
  std::mt19937_64 rng(608);
  std::uniform_real_distribution<double> u(-0.12, 0.12), ua(0, 2 * std::numbers::pi), ut(0, 1);
  int n = 0;
  while (n < 500) {
    const double a = ua(rng);
    const Vec x = Vec(std::cos(a), std::sin(a), 0.6) + Vec(u(rng), u(rng), u(rng));
    if (s.outer.value(x) > s.params.t_outer) continue;
    ++n;
    const double t = ut(rng);
    for (const DeformationField* f : {&s.drot, &s.dtra, &s.dtwist}) {
      const FieldState st = f->evaluate(x, t);
      ASSERT_GT(st.delta_inner, 0.0);
      EXPECT_EQ(st.blend.zone, BlendZone::OuterTube);
      EXPECT_EQ(st.velocity, Vec::Zero());
      EXPECT_EQ(f->jacobian(x, t), Mat::Zero());
    }
  }
}

// Point on A→B where g(x) = target, by bisection (g(A) > target > g(B)).
template <class G>
Vec bisect(const Vec& A, const Vec& B, double target, G g) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 200 && hi - lo > 1e-17; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(A + mid * (B - A)) > target ? lo : hi) = mid;
  }
  return A + lo * (B - A);
}

// Rays (rest frame) from support points into the inner ring, and into the outer ring.
const std::vector<std::pair<Vec, Vec>>& inner_rays() {
  static const std::vector<std::pair<Vec, Vec>> r = {
      {Vec(0.2, 0.1, 2.6), Vec(0.5 * (1 + std::cos(std::numbers::pi / 4)), 0.5 * std::sin(std::numbers::pi / 4), 3.4)},
      {Vec(-0.3, 0.4, 2.9), Vec(std::cos(3 * std::numbers::pi / 4), std::sin(3 * std::numbers::pi / 4), 3.4)},
      {Vec(0.0, -0.2, 2.2), Vec(0.0, -0.92, 3.38)}};
  return r;
}
const std::vector<std::pair<Vec, Vec>>& outer_rays() {
  static const std::vector<std::pair<Vec, Vec>> r = {
      {Vec(0.2, 0.1, 1.4), Vec(std::cos(std::numbers::pi / 2), std::sin(std::numbers::pi / 2), 0.6)},
      {Vec(-0.3, -0.4, 1.1), Vec(-0.9, -0.38, 0.62)},
      {Vec(0.5, 0.0, 1.5), Vec(0.92, 0.0, 0.55)}};
  return r;
}

// §8.13: v → rigid velocity as δ_i → 0⁺ (|v − v_rigid| = O(δ_i²), J_v − J_rigid = O(δ_i)) and v, J_v → 0 as
// δ_o → 0⁺ (O(δ_o²) and O(δ_o)), checked at δ = 1e-2, 1e-3, 1e-4 at t = 0 and t = 0.6.
TEST(VectorField, LimitsAtTubeSurfaces) {
  const Rig s;
  for (const DeformationField* f : {&s.drot, &s.dtra}) {
    for (double t : {0.0, 0.6}) {
      auto di = [&](const Vec& x) { return f->inner_distance(x, t, false).value - s.params.t_inner; };
      auto dd = [&](const Vec& x) { return f->outer().value(x) - s.params.t_outer; };
      const double vscale = f == &s.drot ? s.rot.angle * 2.0 : s.tra.offset.norm();  // |v_rigid| scale
      for (const auto& [A0, B0] : inner_rays()) {
        const Vec A = f->motion().apply(A0, t), B = f->motion().apply(B0, t);
        ASSERT_GT(di(A), 0.05);
        ASSERT_LT(di(B), 0.0);
        std::vector<double> ev, eJ;
        for (double eps : {1e-2, 1e-3, 1e-4}) {
          const Vec x = bisect(A, B, eps, di);
          ev.push_back((f->velocity(x, t) - rigid_velocity(s, *f, x)).norm());
          eJ.push_back((f->jacobian(x, t) - rigid_jacobian(s, *f)).norm());
        }
        // 1 − b² = O(δ_i³) and ∇b = O(δ_i²): the deviation shrinks ≥ 50× per decade (ideal 100×) and
        // is ≤ 10·vscale·δ_i²/δ_o³-ish; assert ≤ 1e-6·vscale at δ_i = 1e-4.
        EXPECT_GT(ev[0] / ev[1], 50.0);
        EXPECT_GT(ev[1] / ev[2], 50.0);
        EXPECT_LT(ev[2], 1e-6 * vscale);
        // J_v deviation ~ e·H_b = O(δ_i): ≥ 5× per decade (ideal 10×).
        EXPECT_GT(eJ[0] / eJ[1], 5.0);
        EXPECT_GT(eJ[1] / eJ[2], 5.0);
        EXPECT_LT(eJ[2], 1e-2 * vscale);
      }
      for (const auto& [A, B] : outer_rays()) {
        ASSERT_GT(dd(A), 0.05);
        ASSERT_LT(dd(B), 0.0);
        std::vector<double> ev, eJ;
        for (double eps : {1e-2, 1e-3, 1e-4}) {
          const Vec x = bisect(A, B, eps, dd);
          ev.push_back(f->velocity(x, t).norm());
          eJ.push_back(f->jacobian(x, t).norm());
        }
        EXPECT_GT(ev[0] / ev[1], 50.0);
        EXPECT_GT(ev[1] / ev[2], 50.0);
        EXPECT_LT(ev[2], 1e-6 * vscale);
        EXPECT_GT(eJ[0] / eJ[1], 5.0);
        EXPECT_GT(eJ[1] / eJ[2], 5.0);
        EXPECT_LT(eJ[2], 1e-2 * vscale);
      }
    }
  }
}

// §8.14: continuity of v and J_v across δ_i = 0 and δ_o = 0. From a point x₀ on the tube surface,
// march ±ε along n = ∇d/|∇d|: the one-sided values agree to O(ε). Bounds: |Δv| ≤ 2ε·sup‖J_v‖ (mean
// value theorem; sup over the two sides, ×1.5 for the segment in between), and ΔJ ≤ K·ε with a
// constant K that does not grow as ε shrinks (checked as ΔJ(ε)/ε ≤ 2·ΔJ(10ε)/(10ε) + slack).
TEST(VectorField, ContinuityAcrossTubeSurfaces) {
  const Rig s;
  for (const DeformationField* f : {&s.drot, &s.dtra}) {
    for (double t : {0.0, 0.35, 1.0}) {
      auto di = [&](const Vec& x) { return f->inner_distance(x, t, false).value - s.params.t_inner; };
      auto dd = [&](const Vec& x) { return f->outer().value(x) - s.params.t_outer; };
      auto check = [&](const Vec& x0, const Vec& grad, const char* which) {
        const Vec n = grad.normalized();
        std::vector<double> dJ_over_eps;
        for (double eps : {1e-3, 1e-4, 1e-5}) {
          const Vec xp = x0 + eps * n, xm = x0 - eps * n;
          const Mat Jp = f->jacobian(xp, t), Jm = f->jacobian(xm, t);
          const double dv = (f->velocity(xp, t) - f->velocity(xm, t)).norm();
          const double Jsup = std::max(Jp.norm(), Jm.norm());
          EXPECT_LE(dv, 3.0 * eps * Jsup + 1e-15) << which << " eps=" << eps;
          dJ_over_eps.push_back((Jp - Jm).norm() / eps);
        }
        for (size_t i = 1; i < dJ_over_eps.size(); ++i)
          EXPECT_LE(dJ_over_eps[i], 2.0 * dJ_over_eps[i - 1] + 1e-6) << which;
        EXPECT_LT(dJ_over_eps.back(), 1e3) << which;  // a finite Lipschitz-type constant
      };
      for (const auto& [A0, B0] : inner_rays()) {
        const Vec x0 = bisect(f->motion().apply(A0, t), f->motion().apply(B0, t), 0.0, di);
        check(x0, f->inner_distance(x0, t, false).gradient, "inner");
      }
      for (const auto& [A, B] : outer_rays()) {
        const Vec x0 = bisect(A, B, 0.0, dd);
        check(x0, f->outer().evaluate(x0, false).gradient, "outer");
      }
    }
  }
}

// The zone clamps propagate: blended_velocity with b = 1, ∇b = 0 is ∇e×∇f; with b = 0 it is 0.
TEST(VectorField, ClampedBlendGivesInnerAndZeroFields) {
  const Rig s;
  BlendValue one;
  one.b = 1.0;
  one.zone = BlendZone::InnerTube;
  BlendValue zero;
  zero.zone = BlendZone::OuterTube;
  std::mt19937_64 rng(609);
  std::uniform_real_distribution<double> u(-2, 4);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec x(u(rng), u(rng), u(rng));
    for (const MotionField* f : {&s.frot, &s.ftra, &s.ftwist}) {
      const ScalarPair ef = evaluate_scalar_pair(*f, x);
      EXPECT_EQ(blended_velocity(ef, one), Vec(ef.grad_e.cross(ef.grad_f)));
      EXPECT_EQ(brute_force_velocity(ef, one), Vec(ef.grad_e.cross(ef.grad_f)));
      EXPECT_EQ(blended_velocity(ef, zero), Vec::Zero());
      EXPECT_EQ(blended_jacobian(ef, zero), Mat::Zero());
    }
  }
}

}  // namespace
}  // namespace vfsd
