// docs/method.md §8 item 10 (contact during the motion) and the tube-radius bound of §4b.
#include "deform/preflight.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "deform/vfsd_deformer.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

std::vector<Eigen::Vector3d> ring(double z, int n = 8) {
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < n; ++j) p.emplace_back(std::cos(2 * M_PI * j / n), std::sin(2 * M_PI * j / n), z);
  return p;
}

TEST(Preflight, TubeRadiusBoundsEveryTubePoint) {
  // Random points with d ≤ t must lie within the estimated radius of the polygon.
  const PolygonDistance poly(ring(0.0), 2);
  for (double t : {0.05, 0.1, 0.2}) {
    const double r = tube_radius(poly, t);
    EXPECT_GT(r, 1.4 * t);                      // docs/method.md §4b: ≈1.42–1.56·t at the vertices
    EXPECT_LE(r, std::sqrt(8.0) * t * 1.0201);  // d ≥ n^(−1/k)·min l_j
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int inside = 0;
    for (int i = 0; i < 200000; ++i) {
      const Eigen::Vector3d x(1.3 * u(rng), 1.3 * u(rng), 0.6 * u(rng));
      if (poly.value(x) <= t) {
        ++inside;
        EXPECT_LE(poly.true_distance(x), r);
      }
    }
    EXPECT_GT(inside, 100);
  }
}

TEST(Preflight, SegmentSegmentDistanceMatchesSampling) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    Eigen::Vector3d c(u(rng), u(rng), u(rng)), d(u(rng), u(rng), u(rng));
    if (i % 10 == 0) d = c + 2.0 * (b - a);  // parallel
    if (i % 17 == 0) d = c;                  // degenerate
    double brute = 1e300;
    for (int p = 0; p <= 400; ++p)
      for (int q = 0; q <= 400; ++q)
        brute = std::min(brute, ((a + (b - a) * (p / 400.0)) - (c + (d - c) * (q / 400.0))).norm());
    const double exact = segment_segment_distance(a, b, c, d);
    EXPECT_LE(exact, brute + 1e-12);
    EXPECT_GT(exact, brute - 0.01);  // sampling resolution 1/400 of segments of length ≤ 3.5
  }
}

TEST(Preflight, AcceptsSeparatedRingsAndRefusesTouchingOnes) {
  // The passing 90° setup of docs/method.md §6.2 (rings at 0.6 and 3.4, joint midway) and its failing one (1 and 3).
  const auto motion = RigidMotion::rotation(Eigen::Vector3d::UnitX(), M_PI / 2, Eigen::Vector3d(0, 0, 2));
  const PreflightReport ok = preflight_tubes(PolygonDistance(ring(3.4), 2), 0.1, PolygonDistance(ring(0.6), 2), 0.1, motion);
  EXPECT_TRUE(ok.ok) << ok.message;
  const PreflightReport bad = preflight_tubes(PolygonDistance(ring(3.0), 2), 0.1, PolygonDistance(ring(1.0), 2), 0.1, motion);
  EXPECT_FALSE(bad.ok);
  EXPECT_THAT(bad.message, ::testing::HasSubstr("touch"));
  EXPECT_GT(bad.time_of_min_gap, 0.5);  // they meet late in the motion, not at rest
}

TEST(Preflight, LongMotionsAreJudgedBetweenSamplesNotRefusedForTheirSampling) {
  // A translation by 30,000 straight away from the outer ring (2.8 apart at rest, radii 0.148 each) was
  // refused: half a sample's travel (3.7) was added to the radii. Now the gap's Lipschitz bound clears it.
  const PolygonDistance inner(ring(3.4), 2), outer(ring(0.6), 2);
  const PreflightReport away = preflight_tubes(inner, 0.1, outer, 0.1, RigidMotion::translation(Eigen::Vector3d(0, 0, 30000), Eigen::Vector3d(0, 0, 3.4)));
  EXPECT_TRUE(away.ok) << away.message;
  EXPECT_NEAR(away.min_gap, 2.8, 1e-9);
  // Passing over the outer ring 0.5 above it, 10,000 along x: the closest approach falls between the 4,097
  // uniform samples (2.44 of travel apart), so clearing it needs bisected intervals.
  std::vector<Eigen::Vector3d> start = ring(1.1);
  for (auto& p : start) p.x() -= 5000;
  const PreflightReport pass = preflight_tubes(PolygonDistance(start, 2), 0.1, outer, 0.1,
                                               RigidMotion::translation(Eigen::Vector3d(10000, 0, 0), Eigen::Vector3d(-5000, 0, 1.1)));
  EXPECT_TRUE(pass.ok) << pass.message;
  EXPECT_GT(pass.time_samples, 4097);
  EXPECT_GE(pass.min_gap, 0.5 - 1e-9);  // the true closest approach is 0.5 (ring above ring)
  EXPECT_LT(pass.min_gap, 0.5 + 0.5 * 2.44);  // a sample within half the uniform spacing of it
  // The same pass 0.2 above the ring comes within the radii (0.296): refused, naming the touch.
  for (auto& p : start) p.z() -= 0.3;
  const PreflightReport low = preflight_tubes(PolygonDistance(start, 2), 0.1, outer, 0.1,
                                              RigidMotion::translation(Eigen::Vector3d(10000, 0, 0), Eigen::Vector3d(-5000, 0, 0.8)));
  EXPECT_FALSE(low.ok);
  EXPECT_THAT(low.message, ::testing::HasSubstr("touch"));
  EXPECT_LE(low.min_gap, low.inner_radius + low.outer_radius);
  EXPECT_NEAR(low.time_of_min_gap, 0.5, 1e-3);
}

TEST(Preflight, PrunedSearchFindsTheBruteForceMinimum) {
  // preflight_tubes skips segment pairs whose bounding-sphere bound cannot beat the gap so far; the gap,
  // its time and place must be those of the full search over the same time samples.
  // The full search, over the same samples with the same moved points, earliest t on exact ties.
  const auto brute = [](const std::vector<Eigen::Vector3d>& ip, const std::vector<Eigen::Vector3d>& op,
                        const RigidMotion& motion, int samples, double* when, Eigen::Vector3d* where) {
    double best = INFINITY;
    const std::size_t ni = ip.size(), no = op.size();
    for (int k = 0; k <= samples; ++k) {
      const double t = static_cast<double>(k) / samples;
      const Eigen::Matrix3d R = motion.rotation_at(t);
      const Eigen::Vector3d shift = motion.apply(Eigen::Vector3d::Zero(), t);
      for (std::size_t j = 0; j < ni; ++j)
        for (std::size_t m = 0; m < no; ++m) {
          Eigen::Vector3d cp;
          const double g = segment_segment_distance(R * ip[j] + shift, R * ip[(j + 1) % ni] + shift, op[m],
                                                    op[(m + 1) % no], &cp);
          if (g < best) best = g, *when = t, *where = cp;
        }
    }
    return best;
  };
  const std::vector<RigidMotion> motions = {
      RigidMotion::rotation(Eigen::Vector3d::UnitX(), M_PI / 2, Eigen::Vector3d(0, 0, 2)),
      RigidMotion::rotation(Eigen::Vector3d(1, 1, 0), -M_PI / 3, Eigen::Vector3d(0.3, 0, 1.5)),
      RigidMotion::translation(Eigen::Vector3d(0.5, -0.2, -1.2), Eigen::Vector3d(0, 0, 3))};
  for (const RigidMotion& motion : motions) {
    const std::vector<Eigen::Vector3d> ip = ring(3.2, 13), op = ring(0.8, 9);
    const PreflightReport rep = preflight_tubes(PolygonDistance(ip, 2), 0.1, PolygonDistance(op, 2), 0.1, motion);
    double when = -1;
    Eigen::Vector3d where;
    ASSERT_EQ(rep.time_samples, rep.uniform_samples);  // no bisection: the samples are the uniform ones
    const double gap = brute(ip, op, motion, rep.uniform_samples - 1, &when, &where);
    EXPECT_EQ(rep.min_gap, gap);
    EXPECT_EQ(rep.time_of_min_gap, when);
    EXPECT_EQ(rep.where, where);
  }
}

TEST(Preflight, DeformerRefusesTouchingTubesWithAMessage) {
  const auto P = test::cylinder_problem({.z_inner = 3.0, .z_outer = 1.0});
  VfsdDeformer d;
  d.prepare(P);
  try {
    d.deform(1.0);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("pre-flight"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("at t = "));
  }
  EXPECT_NO_THROW(d.deform(0.3));  // a smaller bend keeps them apart
}

}  // namespace
}  // namespace vfsd
