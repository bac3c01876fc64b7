// Tests of field/blend: docs/method.md §4c and §8 items 6–9.
#include "field/blend.h"
#include "field_fixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "field/polygon_distance.h"

namespace vfsd {
namespace {

using test::Mat;
using test::Vec;
using test::random_vec;
using test::ring;

// The reference cylinder set-up: radius-1 octagons at z = 3.4 (inner) and z = 0.6 (outer), t = 0.1.
struct Cylinder {
  PolygonDistance inner{ring(1.0, 3.4), 2};
  PolygonDistance outer{ring(1.0, 0.6), 2};
  BlendParams params{};  // t_i = t_o = 0.1, ω = 1
};

DistanceValue synthetic(double value, const Vec& grad, const Mat& hess = Mat::Zero()) {
  DistanceValue d;
  d.value = value;
  d.gradient = grad;
  d.hessian = hess;
  return d;
}

Mat random_symmetric(std::mt19937_64& rng, double scale) {
  Mat A;
  std::uniform_real_distribution<double> u(-scale, scale);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) A(i, j) = u(rng);
  return 0.5 * (A + A.transpose());
}

// Random point inside the radius-1 cylinder between the rings.
Vec random_cylinder_point(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1), z(0.6, 3.4);
  for (;;) {
    const Vec x(u(rng), u(rng), z(rng));
    if (x.head<2>().squaredNorm() <= 1.0) return x;
  }
}

double end_cap_clearance(const PolygonDistance& poly, const Vec& x) {
  double c = 1e300;
  for (const Segment& s : poly.segments()) {
    c = std::min(c, std::abs((x - s.p).dot(s.s_hat)));
    c = std::min(c, std::abs((x - s.p - s.s).dot(s.s_hat)));
  }
  return c;
}

// Reference values in long double: ρ, b = 1/(1+ρ), β = ρ/(1+ρ)².
struct Ref {
  long double rho, b, beta;
};
Ref reference(double di, double dd, const BlendParams& p) {
  const long double q = static_cast<long double>(di) / dd;
  const long double rho = static_cast<long double>(p.w_outer) / p.w_inner * q * q * q;
  return {rho, 1.0L / (1.0L + rho), rho / ((1.0L + rho) * (1.0L + rho))};
}

// §8.6: exact clamping and zones.
TEST(Blend, ClampsInsideTubes) {
  const BlendParams p{};
  const Vec g(0.3, -0.4, 0.5);
  const Mat H = Mat::Identity();
  // δ_i ≤ 0 (also exactly 0), whatever δ_o (inner checked first, also when δ_o ≤ 0).
  for (double di : {-0.1, -1e-12, 0.0}) {
    for (double dd : {-0.05, 0.0, 1e-9, 0.3, 10.0}) {
      const BlendValue bv = blend(synthetic(p.t_inner + di, g, H), synthetic(p.t_outer + dd, g, H), p, true);
      EXPECT_EQ(bv.b, 1.0);
      EXPECT_EQ(bv.zone, BlendZone::InnerTube);
      EXPECT_EQ(bv.gradient, Vec::Zero());
      EXPECT_EQ(bv.hessian, Mat::Zero());
      EXPECT_EQ(blend_value(di, dd, p), 1.0);
    }
  }
  // δ_o ≤ 0 with δ_i > 0.
  for (double di : {1e-9, 0.2, 5.0}) {
    for (double dd : {-0.1, -1e-12, 0.0}) {
      const BlendValue bv = blend(synthetic(p.t_inner + di, g, H), synthetic(p.t_outer + dd, g, H), p, true);
      EXPECT_EQ(bv.b, 0.0);
      EXPECT_EQ(bv.zone, BlendZone::OuterTube);
      EXPECT_EQ(bv.gradient, Vec::Zero());
      EXPECT_EQ(bv.hessian, Mat::Zero());
      EXPECT_EQ(blend_value(di, dd, p), 0.0);
    }
  }
  const BlendValue mid = blend(synthetic(0.3, g), synthetic(0.3, -g), p, false);
  EXPECT_EQ(mid.zone, BlendZone::Between);
  EXPECT_EQ(mid.b, 0.5);  // equal δ and weights: ρ = 1 exactly
}

// §8.6: b ∈ [0,1] and β = b(1−b) ∈ [0,¼] with full relative accuracy (computed as ρ/(1+ρ)²),
// over δ spanning 1e-12..1e3 and random weights; blend_value agrees with blend().
TEST(Blend, RangeAndAccuracyOnSyntheticInputs) {
  std::mt19937_64 rng(301);
  std::uniform_real_distribution<double> lg(-12, 3), lw(-2, 2);
  for (int trial = 0; trial < 20000; ++trial) {
    BlendParams p;
    p.w_inner = std::pow(10.0, lw(rng));
    p.w_outer = std::pow(10.0, lw(rng));
    const double di = std::pow(10.0, lg(rng)), dd = std::pow(10.0, lg(rng));
    const BlendValue bv = blend(synthetic(p.t_inner + di, Vec::UnitX()), synthetic(p.t_outer + dd, Vec::UnitY()), p, false);
    // δ recovered from d − t carries the rounding of the addition; compare against the δ actually seen.
    const double di_seen = (p.t_inner + di) - p.t_inner, dd_seen = (p.t_outer + dd) - p.t_outer;
    const Ref ref = reference(di_seen, dd_seen, p);
    ASSERT_GE(bv.b, 0.0);
    ASSERT_LE(bv.b, 1.0);
    EXPECT_EQ(bv.zone, BlendZone::Between);
    // 1e-14 relative: a handful of roundings in ρ, 1/(1+ρ) and ρ/(1+ρ)² (each ≤ 1.1e-16).
    EXPECT_NEAR(bv.b, static_cast<double>(ref.b), 1e-14 * static_cast<double>(ref.b));
    EXPECT_NEAR(bv.beta, static_cast<double>(ref.beta), 1e-14 * static_cast<double>(ref.beta)) << di << " " << dd;
    EXPECT_LE(bv.beta, 0.25);
    EXPECT_TRUE(bv.gradient.allFinite());
    EXPECT_DOUBLE_EQ(blend_value(di_seen, dd_seen, p), bv.b);
  }
}

// β stays accurate where b − b² would be 0: δ_i = 1e-6, δ_o = 1 gives ρ = 1e-18 and b = 1 in double.
TEST(Blend, BetaKeepsPrecisionNearOne) {
  const BlendParams p{};
  const BlendValue bv = blend(synthetic(p.t_inner + 1e-6, Vec::UnitX()), synthetic(p.t_outer + 1.0, Vec::UnitY()), p, true);
  const double di = (p.t_inner + 1e-6) - p.t_inner;
  EXPECT_EQ(bv.b, 1.0);
  EXPECT_EQ(bv.b - bv.b * bv.b, 0.0);
  EXPECT_NEAR(bv.beta, di * di * di, 1e-14 * di * di * di);  // ρ/(1+ρ)² = ρ to 1e-18 relative
  // ∇b = 3β(∇d_o/δ_o − ∇d_i/δ_i) ≈ −3δ_i² x̂ (+3e-18 ŷ): still resolved.
  EXPECT_NEAR(bv.gradient.x(), -3 * di * di, 1e-14 * di * di);
}

// b, ∇b and H_b agree with the textbook formulas of §4c at moderate δ (where the direct forms
// are accurate), for random gradients, Hessians and weights.
TEST(Blend, MatchesDirectFormulas) {
  std::mt19937_64 rng(302);
  std::uniform_real_distribution<double> ud(0.02, 2.0), lw(-1, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    BlendParams p;
    p.t_inner = 0.1;
    p.t_outer = 0.2;
    p.w_inner = std::pow(10.0, lw(rng));
    p.w_outer = std::pow(10.0, lw(rng));
    const DistanceValue in = synthetic(p.t_inner + ud(rng), random_vec(rng, -1, 1), random_symmetric(rng, 5));
    const DistanceValue out = synthetic(p.t_outer + ud(rng), random_vec(rng, -1, 1), random_symmetric(rng, 5));
    const double di = in.value - p.t_inner, dd = out.value - p.t_outer;
    const double b = p.w_inner * std::pow(dd, 3) / (p.w_inner * std::pow(dd, 3) + p.w_outer * std::pow(di, 3));
    const double beta = b * (1 - b);
    const Vec grad_g = 3 * (in.gradient / di - out.gradient / dd);
    const Mat H_g = 3 * (in.hessian / di - in.gradient * in.gradient.transpose() / (di * di)) -
                    3 * (out.hessian / dd - out.gradient * out.gradient.transpose() / (dd * dd));
    const Vec grad_b = 3 * beta * (out.gradient / dd - in.gradient / di);
    const Mat H_b = beta * ((1 - 2 * b) * grad_g * grad_g.transpose() - H_g);
    const BlendValue bv = blend(in, out, p, true);
    // Moderate δ (≥ 0.02) and β ≥ 1e-5: the direct forms lose at most ~1e-10 relative to cancellation.
    EXPECT_NEAR(bv.b, b, 1e-14);
    EXPECT_NEAR(bv.beta, beta, 1e-12 * beta + 1e-15);
    EXPECT_LT((bv.gradient - grad_b).norm(), 1e-10 * (1 + grad_b.norm()));
    EXPECT_LT((bv.hessian - H_b).norm(), 1e-10 * (1 + H_b.norm()));
    EXPECT_LT((bv.hessian - bv.hessian.transpose()).norm(), 1e-13 * (1 + H_b.norm()));
  }
}

// Overflow-free quotients: finite results for extreme but positive δ.
TEST(Blend, FiniteForExtremeDeltas) {
  const BlendParams p{};
  const Vec gi(1, 0, 0), go(0, 1, 0);
  const Mat H = Mat::Identity();
  for (double di : {1e-200, 1e-100, 1e-8, 1.0, 1e8, 1e100, 1e200}) {
    for (double dd : {1e-200, 1e-100, 1e-8, 1.0, 1e8, 1e100, 1e200}) {
      // Thresholds 0 so that δ equals the given distance exactly (blend() itself takes any t).
      BlendParams q = p;
      q.t_inner = 0.0;
      q.t_outer = 0.0;
      const BlendValue bv = blend(synthetic(di, gi, H), synthetic(dd, go, H), q, true);
      if (di <= 1e-100 && dd <= 1e-100) continue;  // both tiny: the tubes' contact singularity
      EXPECT_TRUE(std::isfinite(bv.b) && std::isfinite(bv.beta)) << di << " " << dd;
      EXPECT_TRUE(bv.gradient.allFinite()) << di << " " << dd;
      EXPECT_TRUE(bv.hessian.allFinite()) << di << " " << dd;
      EXPECT_GE(bv.b, 0.0);
      EXPECT_LE(bv.b, 1.0);
    }
  }
}

// Ratios between successive levels of a quantity that tends to a finite non-zero limit.
void expect_converging(const std::vector<double>& q, double tol, const char* what) {
  for (size_t i = 0; i < q.size(); ++i) {
    EXPECT_TRUE(std::isfinite(q[i]) && q[i] > 0) << what << " level " << i << " = " << q[i];
    if (i > 0) {
      EXPECT_NEAR(q[i] / q[i - 1], 1.0, tol) << what << " levels " << i - 1 << "," << i;
    }
  }
}

// §8.7 (synthetic inputs): as δ_i → 0⁺, (1−b)/δ_i³ → (ω_o/ω_i)/δ_o³, |∇b|/δ_i² → 3(ω_o/ω_i)|∇d_i|/δ_o³
// and |H_b|/δ_i → 6(ω_o/ω_i)|∇d_i|²/δ_o³ (leading terms of §4c); mirror image as δ_o → 0⁺.
TEST(Blend, VanishingDerivativesAtBothTubesSynthetic) {
  std::mt19937_64 rng(303);
  for (const auto& [wi, wo] : std::vector<std::pair<double, double>>{{1, 1}, {2, 1}, {1, 8}}) {
    BlendParams p;
    p.w_inner = wi;
    p.w_outer = wo;
    const double r = wo / wi;
    const Vec gi = Vec(0.6, 0.0, 0.8) * 0.9, go = Vec(0.0, -0.7, 0.3);
    const Mat Hi = random_symmetric(rng, 1.0), Ho = random_symmetric(rng, 1.0);
    const double far = 0.7;  // the other δ
    std::vector<double> q1, q2, q3, p1, p2, p3;
    for (double eps : {1e-2, 1e-3, 1e-4}) {
      // Inner tube: δ_i = eps. Use t = 0 so that δ equals the given value exactly.
      BlendParams q = p;
      q.t_inner = q.t_outer = 0.0;
      BlendValue bv = blend(synthetic(eps, gi, Hi), synthetic(far, go, Ho), q, true);
      const double rho = r * std::pow(eps / far, 3);
      // 1 − b from the accurate β/b = 1 − b (1.0 − b would carry 1e-16/ρ relative round-off).
      const double one_minus_b = bv.beta / bv.b;
      // Exact relation 1 − b = ρ/(1+ρ): relative deviation from ρ is ρ/(1+ρ) (≤ 3e-6 at 1e-2,
      // ≤ 3e-9 at 1e-3) plus rounding 1e-14; hence also "matches ρ to 1e-6" for δ_i ≤ 1e-3.
      EXPECT_NEAR(one_minus_b / rho, 1.0, 1.01 * rho + 1e-14);
      if (eps <= 1e-3) {
        EXPECT_NEAR(one_minus_b / rho, 1.0, 1e-6);
      }
      // Direct 1.0 − b: b = 1/(1+ρ) is rounded by ≤ 1.1e-16 absolute, i.e. 1.1e-16/ρ relative in 1 − b.
      EXPECT_NEAR((1.0 - bv.b) / rho, 1.0, 3e-16 / rho + 1.01 * rho);
      q1.push_back(one_minus_b / std::pow(eps, 3));
      q2.push_back(bv.gradient.norm() / (eps * eps));
      q3.push_back(bv.hessian.norm() / eps);
      // Limits (leading order; relative corrections O(δ_i/δ_o) and O(δ_i |H_di|)).
      // (1−b)/δ_i³ = (r/δ_o³)/(1+ρ): relative deviation ρ (+ rounding).
      EXPECT_NEAR(q1.back(), r / std::pow(far, 3), (1.01 * rho + 1e-12) * r / std::pow(far, 3));
      EXPECT_NEAR(q2.back(), 3 * r * gi.norm() / std::pow(far, 3), 5 * eps / far * 3 * r / std::pow(far, 3));
      EXPECT_NEAR(q3.back(), 6 * r * gi.squaredNorm() / std::pow(far, 3), 10 * eps / far * 6 * r / std::pow(far, 3));

      // Outer tube: δ_o = eps, δ_i = far.
      bv = blend(synthetic(far, gi, Hi), synthetic(eps, go, Ho), q, true);
      const double sigma = std::pow(eps / far, 3) / r;
      EXPECT_NEAR(bv.b / sigma, 1.0, 1.01 * sigma + 1e-14);
      p1.push_back(bv.b / std::pow(eps, 3));
      p2.push_back(bv.gradient.norm() / (eps * eps));
      p3.push_back(bv.hessian.norm() / eps);
      EXPECT_NEAR(p1.back(), 1 / (r * std::pow(far, 3)), (1.01 * sigma + 1e-12) / (r * std::pow(far, 3)));
      EXPECT_NEAR(p2.back(), 3 * go.norm() / (r * std::pow(far, 3)), 5 * eps / far * 3 / (r * std::pow(far, 3)));
      EXPECT_NEAR(p3.back(), 6 * go.squaredNorm() / (r * std::pow(far, 3)), 10 * eps / far * 6 / (r * std::pow(far, 3)));
    }
    // Successive levels (1e-2 → 1e-3 → 1e-4) agree within 10 %: finite non-zero limits.
    expect_converging(q1, 0.10, "(1-b)/di^3");
    expect_converging(q2, 0.10, "|grad b|/di^2");
    expect_converging(q3, 0.10, "|H_b|/di");
    expect_converging(p1, 0.10, "b/do^3");
    expect_converging(p2, 0.10, "|grad b|/do^2");
    expect_converging(p3, 0.10, "|H_b|/do");
  }
}

// Point on the segment A→B where f(x) = target, by bisection (f(A) > target > f(B)).
template <class F>
Vec bisect(const Vec& A, const Vec& B, double target, F f) {
  double lo = 0, hi = 1;
  for (int it = 0; it < 200 && hi - lo > 1e-17; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(A + mid * (B - A)) > target ? lo : hi) = mid;
  }
  return A + lo * (B - A);
}

// §8.7 with the real polygons of the cylinder: approach the inner tube (δ_i = 1e-2, 1e-3, 1e-4) and
// the outer tube likewise along straight rays from support points to the rings.
TEST(Blend, VanishingDerivativesAtBothTubesRealPolygons) {
  const Cylinder cyl;
  const BlendParams& p = cyl.params;
  auto delta_i = [&](const Vec& x) { return cyl.inner.value(x) - p.t_inner; };
  auto delta_o = [&](const Vec& x) { return cyl.outer.value(x) - p.t_outer; };
  const std::vector<std::pair<Vec, Vec>> inner_rays = {
      {Vec(0.2, 0.1, 2.6), 0.5 * (cyl.inner.points()[0] + cyl.inner.points()[1])},
      {Vec(-0.3, 0.4, 2.9), cyl.inner.points()[3]},
      {Vec(0.0, 0.0, 2.0), Vec(0.0, 0.0, 3.4) + 0.9 * (cyl.inner.points()[5] - Vec(0, 0, 3.4))}};
  for (const auto& [A, B] : inner_rays) {
    ASSERT_GT(delta_i(A), 0.05);
    ASSERT_LT(delta_i(B), 0.0);
    std::vector<double> q1, q2, q3;
    for (double eps : {1e-2, 1e-3, 1e-4}) {
      const Vec x = bisect(A, B, eps, delta_i);
      const DistanceValue di = cyl.inner.evaluate(x, true), dd = cyl.outer.evaluate(x, true);
      const double d_i = di.value - p.t_inner, d_o = dd.value - p.t_outer;
      ASSERT_NEAR(d_i, eps, 1e-3 * eps);
      const BlendValue bv = blend(di, dd, p, true);
      EXPECT_GE(bv.b, 1.0 - 1e-5);
      // Normalise by the local δ_o and |∇d_i| so the limit is 1 for each quantity.
      q1.push_back((bv.beta / bv.b) * std::pow(d_o, 3) / std::pow(d_i, 3));
      q2.push_back(bv.gradient.norm() * std::pow(d_o, 3) / (3 * d_i * d_i * di.gradient.norm()));
      q3.push_back(bv.hessian.norm() * std::pow(d_o, 3) / (6 * d_i * di.gradient.squaredNorm()));
    }
    expect_converging(q1, 0.10, "(1-b)/di^3");
    expect_converging(q2, 0.10, "|grad b|/di^2");
    expect_converging(q3, 0.10, "|H_b|/di");
    // At δ_i = 1e-4 the leading terms dominate: (1−b) to O(ρ), the derivatives to O(δ_i(1/δ_o + |H_di|)).
    EXPECT_NEAR(q1.back(), 1.0, 1e-6);
    EXPECT_NEAR(q2.back(), 1.0, 1e-2);
    EXPECT_NEAR(q3.back(), 1.0, 1e-2);
  }
  const std::vector<std::pair<Vec, Vec>> outer_rays = {
      {Vec(0.2, 0.1, 1.4), 0.5 * (cyl.outer.points()[2] + cyl.outer.points()[3])},
      {Vec(-0.3, -0.4, 1.1), cyl.outer.points()[6]}};
  for (const auto& [A, B] : outer_rays) {
    ASSERT_GT(delta_o(A), 0.05);
    ASSERT_LT(delta_o(B), 0.0);
    std::vector<double> q1, q2, q3;
    for (double eps : {1e-2, 1e-3, 1e-4}) {
      const Vec x = bisect(A, B, eps, delta_o);
      const DistanceValue di = cyl.inner.evaluate(x, true), dd = cyl.outer.evaluate(x, true);
      const double d_i = di.value - p.t_inner, d_o = dd.value - p.t_outer;
      ASSERT_NEAR(d_o, eps, 1e-3 * eps);
      const BlendValue bv = blend(di, dd, p, true);
      EXPECT_LE(bv.b, 1e-5);
      q1.push_back(bv.b * std::pow(d_i, 3) / std::pow(d_o, 3));
      q2.push_back(bv.gradient.norm() * std::pow(d_i, 3) / (3 * d_o * d_o * dd.gradient.norm()));
      q3.push_back(bv.hessian.norm() * std::pow(d_i, 3) / (6 * d_o * dd.gradient.squaredNorm()));
    }
    expect_converging(q1, 0.10, "b/do^3");
    expect_converging(q2, 0.10, "|grad b|/do^2");
    expect_converging(q3, 0.10, "|H_b|/do");
    EXPECT_NEAR(q1.back(), 1.0, 1e-6);
    EXPECT_NEAR(q2.back(), 1.0, 1e-2);
    EXPECT_NEAR(q3.back(), 1.0, 1e-2);
  }
}

// §8.8: ∇b and H_b equal central differences in the support region (both δ > 0.05, away from the
// end-cap planes of every segment by 1e-3), for equal and unequal weights.
TEST(Blend, DerivativesMatchFiniteDifferencesInSupport) {
  const Cylinder cyl;
  std::mt19937_64 rng(304);
  const double h = 1e-6;
  for (const auto& [wi, wo] : std::vector<std::pair<double, double>>{{1, 1}, {4, 1}, {1, 3}}) {
    BlendParams p = cyl.params;
    p.w_inner = wi;
    p.w_outer = wo;
    int checked = 0;
    for (int trial = 0; trial < 3000 && checked < 500; ++trial) {
      const Vec x = random_cylinder_point(rng);
      const DistanceValue di = cyl.inner.evaluate(x, true), dd = cyl.outer.evaluate(x, true);
      if (di.value - p.t_inner < 0.05 || dd.value - p.t_outer < 0.05) continue;
      if (end_cap_clearance(cyl.inner, x) < 1e-3 || end_cap_clearance(cyl.outer, x) < 1e-3) continue;
      ++checked;
      const BlendValue bv = blend(di, dd, p, true);
      Vec g_fd;
      Mat H_fd;
      for (int i = 0; i < 3; ++i) {
        Vec e = Vec::Zero();
        e[i] = h;
        const BlendValue bp = blend(cyl.inner.evaluate(x + e, false), cyl.outer.evaluate(x + e, false), p, false);
        const BlendValue bm = blend(cyl.inner.evaluate(x - e, false), cyl.outer.evaluate(x - e, false), p, false);
        g_fd[i] = (bp.b - bm.b) / (2 * h);
        H_fd.col(i) = (bp.gradient - bm.gradient) / (2 * h);
      }
      // Truncation h²|∇³b| with δ ≥ 0.05 (|∇³b| ≲ 1e4) ≲ 1e-8, round-off ε/h ~ 1e-10: 1e-7 for ∇b;
      // H_b from differences of ∇b: same orders, 1e-6·max(1,|H_b|).
      EXPECT_LT((g_fd - bv.gradient).lpNorm<Eigen::Infinity>(), 1e-7) << x.transpose();
      EXPECT_LT((H_fd - bv.hessian).lpNorm<Eigen::Infinity>(), 1e-6 * std::max(1.0, bv.hessian.norm()))
          << x.transpose();
    }
    EXPECT_GE(checked, 500);
  }
}

// §8.9: the b = ½ level sits where δ_i/δ_o = (ω_i/ω_o)^(1/3); in 1D (δ_i = x, δ_o = G − x) at fractions
// 0.500, 0.558, 0.667, 0.333 of the gap for 1:1, 2:1, 8:1, 1:8.
TEST(Blend, WeightsMoveTheHalfLevel) {
  const std::vector<std::tuple<double, double, double>> table = {
      {1, 1, 0.500}, {2, 1, 0.558}, {8, 1, 0.667}, {1, 8, 0.333}};
  for (const auto& [wi, wo, fraction] : table) {
    BlendParams p;
    p.w_inner = wi;
    p.w_outer = wo;
    const double c = std::cbrt(wi / wo);
    // δ_i/δ_o = c gives b = ½ up to rounding of c³ (1e-15).
    for (double lambda : {1e-3, 0.1, 1.0, 7.0}) EXPECT_NEAR(blend_value(lambda * c, lambda, p), 0.5, 1e-15);
    for (double G : {0.25, 1.0, 2.0}) {
      // b is decreasing in x on (0, G); bisect b(x) = ½.
      double lo = 0, hi = G;
      for (int it = 0; it < 200; ++it) {
        const double mid = 0.5 * (lo + hi);
        (blend_value(mid, G - mid, p) > 0.5 ? lo : hi) = mid;
      }
      const double x_half = 0.5 * (lo + hi);
      EXPECT_NEAR(x_half / G, c / (1 + c), 1e-12);  // exact: bisection to machine precision
      EXPECT_NEAR(x_half / G, fraction, 1e-3);      // docs/method.md §4c's table, quoted to 3 digits
    }
  }
}

// docs/method.md §4c: in 1D with equal weights the steepest slope is 3/G at mid-gap (3× a linear ramp).
TEST(Blend, MaximumSlopeInOneDimension) {
  const BlendParams p0{};
  BlendParams p = p0;
  p.t_inner = p.t_outer = 0.0;
  for (double G : {1.0, 0.5, 0.25}) {
    double max_slope = 0, x_at = 0;
    const int n = 20000;
    for (int i = 1; i < n; ++i) {
      const double x = G * i / n;
      const BlendValue bv = blend(synthetic(x, Vec::UnitX()), synthetic(G - x, -Vec::UnitX()), p, false);
      if (bv.gradient.norm() > max_slope) {
        max_slope = bv.gradient.norm();
        x_at = x;
      }
    }
    // Grid spacing G/2e4 around a quadratic maximum: relative deficit ~1e-8; location to a grid step.
    EXPECT_NEAR(max_slope, 3.0 / G, 1e-6 / G);
    EXPECT_NEAR(x_at, 0.5 * G, 2.0 * G / n);
  }
}

// Real polygons at random points anywhere: b ∈ [0,1] and the zone matches the signs of δ.
TEST(Blend, RangeAndZonesOnRealPolygons) {
  const Cylinder cyl;
  std::mt19937_64 rng(305);
  int zones[3] = {0, 0, 0};
  for (int trial = 0; trial < 20000; ++trial) {
    const Vec x = random_vec(rng, -1.5, 1.5) + Vec(0, 0, 2.0) + Vec(0, 0, random_vec(rng, -0.6, 0.6).z());
    const DistanceValue di = cyl.inner.evaluate(x, false), dd = cyl.outer.evaluate(x, false);
    const BlendValue bv = blend(di, dd, cyl.params, false);
    ASSERT_GE(bv.b, 0.0);
    ASSERT_LE(bv.b, 1.0);
    const double d_i = di.value - cyl.params.t_inner, d_o = dd.value - cyl.params.t_outer;
    const BlendZone expect = d_i <= 0 ? BlendZone::InnerTube : d_o <= 0 ? BlendZone::OuterTube : BlendZone::Between;
    EXPECT_EQ(bv.zone, expect);
    ++zones[static_cast<int>(bv.zone)];
  }
  EXPECT_GT(zones[0], 0);
  EXPECT_GT(zones[1], 0);
  EXPECT_GT(zones[2], 0);
}

}  // namespace
}  // namespace vfsd
