// Tests of field/segment_distance: docs/method.md §4a and §8 items 1–2.
#include "field/segment_distance.h"
#include "field_fixtures.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

namespace vfsd {
namespace {

using test::Mat;
using test::Vec;
using test::random_vec;
using test::ring;

Vec random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec v(n(rng), n(rng), n(rng));
  return v.normalized();
}

// Unit vector perpendicular to s.
Vec perpendicular(const Vec& s, std::mt19937_64& rng) {
  Vec v = random_unit(rng);
  v -= v.dot(s) / s.squaredNorm() * s;
  return v.normalized();
}

// Brute-force distance: min over 10⁴+1 uniform samples of the segment.
double brute_force_distance(const Vec& P, const Vec& Q, const Vec& x) {
  constexpr int kSamples = 10000;
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= kSamples; ++i) {
    const double tau = static_cast<double>(i) / kSamples;
    best = std::min(best, (x - (P + tau * (Q - P))).norm());
  }
  return best;
}

// Distance of x from the two end-cap planes of segment P→Q.
double end_cap_clearance(const Vec& P, const Vec& Q, const Vec& x) {
  const Vec sh = (Q - P).normalized();
  return std::min(std::abs((x - P).dot(sh)), std::abs((x - Q).dot(sh)));
}

TEST(SegmentDistance, MakeSegmentConstants) {
  const Vec P(1, 2, 3), Q(4, 6, 3);
  const Segment seg = make_segment(P, Q);
  EXPECT_FALSE(seg.degenerate);
  EXPECT_EQ(seg.p, P);
  EXPECT_EQ(seg.s, Q - P);
  // 1/|s|² = 1/25 and ŝ = (3,4,0)/5: a few ulps of rounding at most.
  EXPECT_NEAR(seg.inv_len2, 1.0 / 25.0, 1e-16);
  EXPECT_NEAR((seg.s_hat - Vec(0.6, 0.8, 0.0)).norm(), 0.0, 1e-15);

  const Segment deg = make_segment(P, P);
  EXPECT_TRUE(deg.degenerate);
  EXPECT_EQ(deg.inv_len2, 0.0);
  EXPECT_EQ(deg.s_hat, Vec::Zero());
}

// §8.1: l equals brute force (min over 10⁴ samples) to 1e-4·L.
TEST(SegmentDistance, MatchesBruteForce) {
  std::mt19937_64 rng(101);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec P = random_vec(rng, -2, 2), Q = random_vec(rng, -2, 2);
    const Vec x = random_vec(rng, -3, 3);
    const double L = (Q - P).norm();
    const Segment seg = make_segment(P, Q);
    const DistanceValue dv = segment_distance(seg, x, false);
    const double brute = brute_force_distance(P, Q, x);
    // Sample spacing is L/10⁴, so the nearest sample is at most L/(2·10⁴) farther than the exact
    // closest point: |l − brute| ≤ 0.5e-4·L; 1e-4·L is the bound of docs/method.md §8.1.
    EXPECT_NEAR(dv.value, brute, 1e-4 * L) << "trial " << trial;
    // The exact distance can never exceed a sampled one (beyond rounding, 1e-12).
    EXPECT_LE(dv.value, brute + 1e-12);
    EXPECT_FALSE(dv.on_curve);
  }
}

// §8.1: exact at endpoints (end-cap zones) and at interior projections.
TEST(SegmentDistance, ExactAtEndpointsAndInteriorProjections) {
  std::mt19937_64 rng(102);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec P = random_vec(rng, -2, 2), Q = random_vec(rng, -2, 2);
    const Segment seg = make_segment(P, Q);
    const Vec s = Q - P;
    const Vec n = perpendicular(s, rng);
    const double h = std::uniform_real_distribution<double>(0.01, 2.0)(rng);

    // Interior projection: x = P + τ s + h n, n ⟂ s, so l = h exactly; only rounding of x and of the
    // projection (a few ulps of |x|) separates them: 1e-14 relative to the coordinates' scale.
    const double tau = std::uniform_real_distribution<double>(0.05, 0.95)(rng);
    const Vec xi = P + tau * s + h * n;
    const double scale = 1.0 + xi.norm() + P.norm() + Q.norm();
    EXPECT_NEAR(segment_distance(seg, xi, false).value, h, 1e-14 * scale);

    // Beyond P: x = P − a ŝ + h n, the closest point is P, l = √(a² + h²).
    const double a = std::uniform_real_distribution<double>(0.01, 2.0)(rng);
    const Vec xp = P - a * s.normalized() + h * n;
    EXPECT_NEAR(segment_distance(seg, xp, false).value, std::hypot(a, h), 1e-14 * scale);
    // Beyond Q likewise.
    const Vec xq = Q + a * s.normalized() + h * n;
    EXPECT_NEAR(segment_distance(seg, xq, false).value, std::hypot(a, h), 1e-14 * scale);
    // The distance to the endpoints themselves: x = endpoint + offset, offset pointing outward.
    EXPECT_NEAR(segment_distance(seg, xp, false).value, (xp - P).norm(), 1e-14 * scale);
    EXPECT_NEAR(segment_distance(seg, xq, false).value, (xq - Q).norm(), 1e-14 * scale);
  }
}

TEST(SegmentDistance, EndpointsAreOnCurve) {
  const Vec P(0.3, -1.2, 2.0), Q(1.7, 0.4, -0.5);
  const Segment seg = make_segment(P, Q);
  for (const Vec& x : {P, Q}) {
    const DistanceValue dv = segment_distance(seg, x, true);
    EXPECT_TRUE(dv.on_curve);
    EXPECT_EQ(dv.value, 0.0);
    EXPECT_EQ(dv.gradient, Vec::Zero());
    EXPECT_EQ(dv.hessian, Mat::Zero());
  }
}

// Points on the segment's interior, computed in floating point (so |r| is rounding noise of order
// ε|x|), must be reported on the curve with value 0, not a rounding residue with a random gradient.
TEST(SegmentDistance, InteriorPointsAreOnCurve) {
  std::mt19937_64 rng(103);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec P = random_vec(rng, -3, 3), Q = random_vec(rng, -3, 3);
    const Segment seg = make_segment(P, Q);
    const double tau = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
    const Vec x = P + tau * (Q - P);
    const DistanceValue dv = segment_distance(seg, x, true);
    EXPECT_TRUE(dv.on_curve) << "trial " << trial << " residue " << segment_offset(seg, x).norm();
    EXPECT_EQ(dv.value, 0.0);
    EXPECT_TRUE(dv.gradient.allFinite());
    EXPECT_EQ(dv.gradient, Vec::Zero());
  }
}

// §8.1: degenerate segments are the point P.
TEST(SegmentDistance, DegenerateSegmentIsAPoint) {
  std::mt19937_64 rng(104);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec P = random_vec(rng, -2, 2);
    const Vec Q = P + Vec(1e-14, -1e-14, 0.5e-14);  // below 1e-12·max(1,|P|): degenerate
    const Segment seg = make_segment(P, Q);
    ASSERT_TRUE(seg.degenerate);
    const Vec x = random_vec(rng, -3, 3);
    const DistanceValue dv = segment_distance(seg, x, true);
    // r = x − P is computed directly: value and gradient agree with the point distance to rounding.
    const double l = (x - P).norm();
    EXPECT_NEAR(dv.value, l, 1e-15 * (1.0 + l));
    EXPECT_NEAR((dv.gradient - (x - P) / l).norm(), 0.0, 1e-15);
    // Point Hessian (I − nnᵀ)/l.
    const Vec n = (x - P) / l;
    EXPECT_NEAR((dv.hessian - (Mat::Identity() - n * n.transpose()) / l).norm(), 0.0, 1e-14 / l);
  }
  // Exactly P = Q.
  const Segment seg = make_segment(Vec(1, 1, 1), Vec(1, 1, 1));
  EXPECT_DOUBLE_EQ(segment_distance(seg, Vec(1, 1, 3), false).value, 2.0);
  EXPECT_TRUE(segment_distance(seg, Vec(1, 1, 1), false).on_curve);
}

// §8.2: ∇l equals central differences (h = 1e-6) to 1e-7 and |∇l| = 1 off the segment.
TEST(SegmentDistance, GradientMatchesCentralDifferences) {
  std::mt19937_64 rng(105);
  const double h = 1e-6;
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vec P = random_vec(rng, -2, 2), Q = random_vec(rng, -2, 2);
    const Segment seg = make_segment(P, Q);
    const Vec x = random_vec(rng, -3, 3);
    const DistanceValue dv = segment_distance(seg, x, false);
    if (dv.value < 0.05) continue;  // keep h ≪ l (l'' ~ 1/l)
    ++checked;
    // |∇l| = |r|/l = 1 up to rounding of one normalisation.
    EXPECT_NEAR(dv.gradient.norm(), 1.0, 1e-15);
    Vec fd;
    for (int i = 0; i < 3; ++i) {
      Vec e = Vec::Zero();
      e[i] = h;
      fd[i] = (segment_distance(seg, x + e, false).value - segment_distance(seg, x - e, false).value) / (2 * h);
    }
    // Central differences: truncation h²|l'''|/6 ~ 1e-12/l², round-off ε·l/h ~ 1e-9; the bound of
    // docs/method.md §8.2 is 1e-7.
    EXPECT_LT((fd - dv.gradient).lpNorm<Eigen::Infinity>(), 1e-7) << "trial " << trial;
  }
  EXPECT_GT(checked, 300);
}

// §4a: Hessian vs central differences of the analytic gradient, in the interior slab and in the
// end-cap zones, staying 1e-3 away from the end-cap planes where H jumps by ŝŝᵀ/l.
TEST(SegmentDistance, HessianMatchesFiniteDifferencesOfGradient) {
  std::mt19937_64 rng(106);
  const double h = 1e-6;
  int interior = 0, cap = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec P = random_vec(rng, -2, 2), Q = random_vec(rng, -2, 2);
    const Segment seg = make_segment(P, Q);
    const Vec x = random_vec(rng, -3, 3);
    if (end_cap_clearance(P, Q, x) < 1e-3) continue;
    bool in_slab = false;
    segment_offset(seg, x, &in_slab);
    const DistanceValue dv = segment_distance(seg, x, true);
    if (dv.value < 0.05) continue;
    (in_slab ? interior : cap)++;
    Mat fd;
    for (int i = 0; i < 3; ++i) {
      Vec e = Vec::Zero();
      e[i] = h;
      fd.col(i) = (segment_distance(seg, x + e, false).gradient - segment_distance(seg, x - e, false).gradient) / (2 * h);
    }
    // Truncation h²|∇⁴l| ~ 1e-12/l³ ≤ 1e-8, round-off ε/h ~ 2e-10; 1e-7 leaves margin yet would catch
    // a missing ŝŝᵀ/l term (≥ 1/6 here).
    EXPECT_LT((fd - dv.hessian).lpNorm<Eigen::Infinity>(), 1e-7) << "trial " << trial << (in_slab ? " slab" : " cap");
    // The Hessian is symmetric and annihilates the gradient direction.
    EXPECT_LT((dv.hessian - dv.hessian.transpose()).norm(), 1e-14 / dv.value);
    EXPECT_LT((dv.hessian * dv.gradient).norm(), 1e-14 / dv.value);
  }
  EXPECT_GT(interior, 100);
  EXPECT_GT(cap, 100);
}

// The closed forms of the two zones, checked directly.
TEST(SegmentDistance, HessianClosedFormsPerZone) {
  const Vec P(0, 0, 0), Q(2, 0, 0);
  const Segment seg = make_segment(P, Q);
  // Slab: x = (1, 0, 0.5): n = ẑ, H = (I − x̂x̂ᵀ − ẑẑᵀ)/0.5 = diag(0, 2, 0).
  DistanceValue dv = segment_distance(seg, Vec(1, 0, 0.5), true);
  EXPECT_NEAR((dv.hessian - Eigen::Vector3d(0, 2, 0).asDiagonal().toDenseMatrix()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((dv.gradient - Vec(0, 0, 1)).norm(), 0.0, 1e-15);
  // End cap beyond Q: x = (2.3, 0, 0.4): r = (0.3, 0, 0.4), l = 0.5, H = (I − nnᵀ)/l.
  dv = segment_distance(seg, Vec(2.3, 0, 0.4), true);
  const Vec n(0.6, 0, 0.8);
  EXPECT_NEAR(dv.value, 0.5, 1e-15);
  EXPECT_NEAR((dv.hessian - (Mat::Identity() - n * n.transpose()) / 0.5).norm(), 0.0, 1e-14);
}

}  // namespace
}  // namespace vfsd
