// Tests of field/polygon_distance: docs/method.md §4b and §8 items 3–5.
#include "field/polygon_distance.h"
#include "field_fixtures.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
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

std::vector<Vec> regular_polygon(int n, double radius, double z) {
  std::vector<Vec> pts;
  for (int j = 0; j < n; ++j) {
    const double a = 2.0 * std::numbers::pi * j / n;
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  }
  return pts;
}

// A non-planar, irregular closed polygon (a wobbly ring).
std::vector<Vec> wobbly_polygon(int n) {
  std::vector<Vec> pts;
  for (int j = 0; j < n; ++j) {
    const double a = 2.0 * std::numbers::pi * j / n;
    const double r = 1.0 + 0.25 * std::sin(3 * a);
    pts.emplace_back(r * std::cos(a), 0.8 * r * std::sin(a), 0.3 * std::cos(2 * a));
  }
  return pts;
}

// Smallest distance of x from any end-cap plane of any segment (where d is only C1).
double end_cap_clearance(const PolygonDistance& poly, const Vec& x) {
  double c = 1e300;
  for (const Segment& s : poly.segments()) {
    c = std::min(c, std::abs((x - s.p).dot(s.s_hat)));
    c = std::min(c, std::abs((x - s.p - s.s).dot(s.s_hat)));
  }
  return c;
}

double min_segment_distance(const PolygonDistance& poly, const Vec& x) {
  double m = 1e300;
  for (const Segment& s : poly.segments()) m = std::min(m, segment_distance(s, x, false).value);
  return m;
}

TEST(PolygonDistance, InvalidInputThrows) {
  EXPECT_THROW(PolygonDistance({Vec(0, 0, 0), Vec(1, 0, 0)}, 2), InvalidInput);
  EXPECT_THROW(PolygonDistance(regular_polygon(8, 1, 0), 0), InvalidInput);
  EXPECT_THROW(PolygonDistance(regular_polygon(8, 1, 0), -2), InvalidInput);
  auto pts = regular_polygon(8, 1, 0);
  pts[3].y() = std::nan("");
  EXPECT_THROW(PolygonDistance(pts, 2), InvalidInput);
  pts = regular_polygon(8, 1, 0);
  pts[5].z() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(PolygonDistance(pts, 2), InvalidInput);
  EXPECT_NO_THROW(PolygonDistance(regular_polygon(3, 1, 0), 1));
}

TEST(PolygonDistance, AccessorsAndBarycenter) {
  const auto pts = regular_polygon(8, 1.0, 2.5);
  const PolygonDistance poly(pts, 3);
  EXPECT_EQ(poly.k(), 3);
  ASSERT_EQ(poly.points().size(), 8u);
  ASSERT_EQ(poly.segments().size(), 8u);
  // The closing segment joins the last point to the first.
  EXPECT_EQ(poly.segments().back().p, pts.back());
  EXPECT_NEAR((poly.segments().back().p + poly.segments().back().s - pts.front()).norm(), 0.0, 1e-15);
  // Mean of symmetric points: (0, 0, 2.5) to rounding of 8 terms.
  EXPECT_NEAR((poly.barycenter() - Vec(0, 0, 2.5)).norm(), 0.0, 1e-15);
}

// §8.3: n^(−1/k) min_j l_j ≤ d ≤ min_j l_j for k = 1, 2, 3, 5; value() == evaluate().value;
// true_distance == min_j l_j.
TEST(PolygonDistance, BoundsByMinimumSegmentDistance) {
  std::mt19937_64 rng(201);
  for (int k : {1, 2, 3, 5}) {
    for (const auto& pts : {regular_polygon(8, 1.0, 0.0), wobbly_polygon(13)}) {
      const PolygonDistance poly(pts, k);
      const double n = static_cast<double>(pts.size());
      for (int trial = 0; trial < 500; ++trial) {
        const Vec x = random_vec(rng, -2, 2);
        const double m = min_segment_distance(poly, x);
        const double d = poly.value(x);
        const DistanceValue dv = poly.evaluate(x, false);
        // 1e-14 relative: rounding of the stable sum (m/l_j)^k and its root.
        EXPECT_LE(d, m * (1 + 1e-14)) << "k=" << k;
        EXPECT_GE(d, std::pow(n, -1.0 / k) * m * (1 - 1e-14)) << "k=" << k;
        EXPECT_NEAR(dv.value, d, 1e-14 * d);
        EXPECT_NEAR(poly.true_distance(x), m, 1e-14 * m);
      }
    }
  }
}

// Large polygons take the heap paths of value() (> 64 segments) and evaluate() (> 32).
TEST(PolygonDistance, LargePolygonsAgreeWithFormula) {
  std::mt19937_64 rng(202);
  for (int n : {40, 100}) {
    const PolygonDistance poly(wobbly_polygon(n), 2);
    for (int trial = 0; trial < 50; ++trial) {
      const Vec x = random_vec(rng, -2, 2);
      double sum = 0;
      for (const Segment& s : poly.segments()) sum += std::pow(segment_distance(s, x, false).value, -2.0);
      const double direct = std::pow(sum, -0.5);
      // Direct Eq. 6 vs the stable form: both accurate to ~n ulps.
      EXPECT_NEAR(poly.value(x), direct, 1e-13 * direct);
      EXPECT_NEAR(poly.evaluate(x, true).value, direct, 1e-13 * direct);
    }
  }
}

// §8.3: d = 0 on vertices and on edge points, reported on the curve, nothing NaN.
TEST(PolygonDistance, ZeroOnVerticesAndEdges) {
  std::mt19937_64 rng(203);
  for (int k : {1, 2, 3, 5}) {
    const auto pts = wobbly_polygon(11);
    const PolygonDistance poly(pts, k);
    for (size_t j = 0; j < pts.size(); ++j) {
      for (double tau : {0.0, 0.5, std::uniform_real_distribution<double>(0, 1)(rng)}) {
        const Vec x = pts[j] + tau * (pts[(j + 1) % pts.size()] - pts[j]);
        const DistanceValue dv = poly.evaluate(x, true);
        EXPECT_TRUE(dv.on_curve) << "k=" << k << " j=" << j << " tau=" << tau;
        EXPECT_EQ(dv.value, 0.0);
        EXPECT_EQ(poly.value(x), 0.0);
        EXPECT_TRUE(dv.gradient.allFinite());
        EXPECT_TRUE(dv.hessian.allFinite());
        // The true distance is plain min_j |r_j|: a point computed on an edge is off it by rounding only.
        EXPECT_LE(poly.true_distance(x), 1e-15 * (1 + x.norm()));
      }
    }
  }
}

// Near the curve (but off it) d → l_j and ∇d → ∇l_j; everything finite, |∇d| ≤ 1.
TEST(PolygonDistance, ApproachesSegmentDistanceNearCurve) {
  const auto pts = regular_polygon(8, 1.0, 0.0);
  const PolygonDistance poly(pts, 2);
  const Vec mid = 0.5 * (pts[0] + pts[1]);
  const Vec out = mid.normalized();  // outward normal of edge 0 in the ring plane (by symmetry)
  for (double eps : {1e-2, 1e-4, 1e-6, 1e-8}) {
    const DistanceValue dv = poly.evaluate(mid + eps * out, true);
    // d = l − (1/k) l^(k+1) Σ_{i≠j} l_i^(−k) + …, with Σ_{i≠j} l_i^(−2) ≈ 20 here (the two neighbours
    // at ≈ sin(π/8) dominate): |d − l| ≤ 20 l³; the weight of segment 0 is 1 − O(30 l²); the direction
    // r/l carries round-off ~1e-16/l.
    EXPECT_NEAR(dv.value, eps, 20 * eps * eps * eps + 1e-15);
    EXPECT_NEAR((dv.gradient - out).norm(), 0.0, 50 * eps * eps + 1e-15 / eps);
    EXPECT_LE(dv.gradient.norm(), 1 + 1e-12);
    EXPECT_TRUE(dv.hessian.allFinite());
  }
}

// §8.4: ∇d and H_d equal central differences; |∇d| ≤ 1 + 1e-12.
TEST(PolygonDistance, DerivativesMatchFiniteDifferences) {
  std::mt19937_64 rng(204);
  const double h = 1e-6;
  for (int k : {1, 2, 3, 5}) {
    const PolygonDistance poly(wobbly_polygon(9), k);
    int checked = 0;
    for (int trial = 0; trial < 400; ++trial) {
      const Vec x = random_vec(rng, -1.8, 1.8);
      const DistanceValue dv = poly.evaluate(x, true);
      EXPECT_LE(dv.gradient.norm(), 1 + 1e-12);
      if (min_segment_distance(poly, x) < 0.05 || end_cap_clearance(poly, x) < 1e-3) continue;
      ++checked;
      Vec g_fd;
      Mat H_fd;
      for (int i = 0; i < 3; ++i) {
        Vec e = Vec::Zero();
        e[i] = h;
        const DistanceValue p = poly.evaluate(x + e, false), m = poly.evaluate(x - e, false);
        g_fd[i] = (p.value - m.value) / (2 * h);
        H_fd.col(i) = (p.gradient - m.gradient) / (2 * h);
      }
      // Gradient: truncation h²|∇³d| ≲ 1e-12·(k+1)²/l² ≲ 1e-8, round-off ε·d/h ~ 1e-10: 1e-7
      // (docs/method.md §8.2 bound).
      EXPECT_LT((g_fd - dv.gradient).lpNorm<Eigen::Infinity>(), 1e-7) << "k=" << k;
      // Hessian (|H| up to (k+1)/l ~ 100): truncation ≲ 1e-12/l³ ~ 1e-8, round-off ε/h: 1e-6 absolute
      // (relative 1e-6 of max(1,|H|)).
      EXPECT_LT((H_fd - dv.hessian).lpNorm<Eigen::Infinity>(), 1e-6 * std::max(1.0, dv.hessian.norm()))
          << "k=" << k;
      EXPECT_LT((dv.hessian - dv.hessian.transpose()).norm(), 1e-12 * std::max(1.0, dv.hessian.norm()));
    }
    EXPECT_GT(checked, 150) << "k=" << k;
  }
}

// |∇d| ≤ 1 + 1e-12 also close to the curve, where the weights are extreme.
TEST(PolygonDistance, GradientNormBoundedEverywhere) {
  std::mt19937_64 rng(205);
  const auto pts = wobbly_polygon(12);
  for (int k : {1, 2, 3, 5}) {
    const PolygonDistance poly(pts, k);
    for (int trial = 0; trial < 2000; ++trial) {
      const size_t j = trial % pts.size();
      const double tau = std::uniform_real_distribution<double>(0, 1)(rng);
      const double r = std::pow(10.0, std::uniform_real_distribution<double>(-9, 0.3)(rng));
      Vec dir = random_vec(rng, -1, 1).normalized();
      const Vec x = pts[j] + tau * (pts[(j + 1) % pts.size()] - pts[j]) + r * dir;
      const DistanceValue dv = poly.evaluate(x, false);
      EXPECT_LE(dv.gradient.norm(), 1 + 1e-12);
      EXPECT_TRUE(std::isfinite(dv.value));
    }
  }
}

// §8.4: ∇d = 0 at the centre of a regular polygon (by symmetry), for several n and k.
TEST(PolygonDistance, GradientVanishesAtCentreOfRegularPolygon) {
  for (int n : {3, 5, 8, 16}) {
    for (int k : {1, 2, 3, 5}) {
      const PolygonDistance poly(regular_polygon(n, 1.3, 0.7), k);
      const DistanceValue dv = poly.evaluate(Vec(0, 0, 0.7), true);
      // Sum of n symmetric unit vectors with equal weights: rounding only, ~n ε.
      EXPECT_LT(dv.gradient.norm(), 1e-14) << "n=" << n << " k=" << k;
      EXPECT_GT(dv.value, 0.0);
    }
  }
}

// docs/method.md §4b: the unit octagon with k = 2 has d(centre) = 0.327 and true distance 0.92. Independent
// check: every segment is at the apothem cos(π/8) from the centre, so d = cos(π/8)·8^(−1/2).
TEST(PolygonDistance, UnitOctagonCentreValue) {
  const PolygonDistance poly(regular_polygon(8, 1.0, 0.0), 2);
  const double d = poly.value(Vec::Zero());
  const double expected = std::cos(std::numbers::pi / 8) / std::sqrt(8.0);  // 0.32664...
  EXPECT_NEAR(d, expected, 1e-15);
  EXPECT_NEAR(d, 0.327, 1e-3);  // docs/method.md §0.7's rounded number
  EXPECT_NEAR(poly.true_distance(Vec::Zero()), std::cos(std::numbers::pi / 8), 1e-15);
  EXPECT_NEAR(poly.true_distance(Vec::Zero()), 0.92, 5e-3);
}

Mat random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

// §8.5: invariance under a rigid motion of polygon and query together (gradient and Hessian
// transform covariantly), under cyclic relabelling and under reversal.
TEST(PolygonDistance, InvarianceUnderRigidMotionRelabellingReversal) {
  std::mt19937_64 rng(206);
  const auto pts = wobbly_polygon(10);
  for (int k : {1, 2, 3, 5}) {
    const PolygonDistance poly(pts, k);
    for (int trial = 0; trial < 100; ++trial) {
      const Mat R = random_rotation(rng);
      const Vec T = random_vec(rng, -3, 3);
      std::vector<Vec> moved;
      for (const Vec& p : pts) moved.push_back(R * p + T);
      const PolygonDistance poly_m(moved, k);

      auto cyc = pts;
      std::rotate(cyc.begin(), cyc.begin() + 1 + trial % (pts.size() - 1), cyc.end());
      const PolygonDistance poly_c(cyc, k);
      auto rev = pts;
      std::reverse(rev.begin(), rev.end());
      const PolygonDistance poly_r(rev, k);

      const Vec x = random_vec(rng, -2, 2);
      const DistanceValue d0 = poly.evaluate(x, true);
      if (d0.on_curve || min_segment_distance(poly, x) < 1e-3) continue;
      const DistanceValue dm = poly_m.evaluate(R * x + T, true);
      const DistanceValue dc = poly_c.evaluate(x, true);
      const DistanceValue dr = poly_r.evaluate(x, true);
      // 1e-12 relative: rounding of the moved coordinates (ε|x|) over d ≳ 1e-3.
      EXPECT_NEAR(dm.value, d0.value, 1e-12 * d0.value) << "k=" << k;
      EXPECT_NEAR(dc.value, d0.value, 1e-12 * d0.value);
      EXPECT_NEAR(dr.value, d0.value, 1e-12 * d0.value);
      // Gradients: ∇d_moved = R∇d (1e-9 absolute: condition ~1/l of the gradient, l ≥ 1e-3).
      EXPECT_LT((dm.gradient - R * d0.gradient).norm(), 1e-9);
      EXPECT_LT((dc.gradient - d0.gradient).norm(), 1e-12);
      EXPECT_LT((dr.gradient - d0.gradient).norm(), 1e-12);
      const double hs = std::max(1.0, d0.hessian.norm());
      EXPECT_LT((dm.hessian - R * d0.hessian * R.transpose()).norm(), 1e-9 * hs);
      EXPECT_LT((dc.hessian - d0.hessian).norm(), 1e-12 * hs);
      EXPECT_LT((dr.hessian - d0.hessian).norm(), 1e-12 * hs);
    }
  }
}

}  // namespace
}  // namespace vfsd
