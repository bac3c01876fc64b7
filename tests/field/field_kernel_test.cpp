// The vectorised field kernel against the scalar DeformationField (issue 8: no accuracy traded silently).
#include "field/field_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/errors.h"

namespace vfsd {
namespace {

std::vector<Eigen::Vector3d> ring(double z, int n) {
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < n; ++j) p.emplace_back(std::cos(2 * M_PI * j / n), std::sin(2 * M_PI * j / n), z);
  return p;
}

DeformationField make_field(const RigidMotion& m, int k, int n_points = 8) {
  return DeformationField(PolygonDistance(ring(3.4, n_points), k), PolygonDistance(ring(0.6, n_points), k),
                          BlendParams{0.1, 0.12, 2.0, 1.0}, m, MotionField::from_motion(m));
}

TEST(FieldKernel, SincosMatchesTheLibrary) {
  // |x| up to 200 rad (angles × time in any sane scenario): error ≤ 4e-16 absolute... allow 1e-15.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-200.0, 200.0);
  for (int rep = 0; rep < 2000; ++rep) {
    LaneArray x, s, c;
    for (int l = 0; l < kLanes; ++l) x[l] = rep < 2 ? (l - 4) * M_PI / 4 : u(rng);
    lane_sincos(x, s, c);
    for (int l = 0; l < kLanes; ++l) {
      EXPECT_NEAR(s[l], std::sin(x[l]), 1e-15) << x[l];
      EXPECT_NEAR(c[l], std::cos(x[l]), 1e-15) << x[l];
    }
  }
}

void expect_parity(const DeformationField& f) {
  const FieldKernel kernel(f);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.2, 1.2), z(0.0, 4.0), t01(0.0, 1.0);
  double worst = 0;
  for (int rep = 0; rep < 500; ++rep) {
    LanePoints p, v;
    LaneArray t;
    for (int l = 0; l < kLanes; ++l) p.x[l] = u(rng), p.y[l] = u(rng), p.z[l] = z(rng), t[l] = t01(rng);
    kernel.velocity(p, t, v);
    LaneArray di, dd;
    kernel.deltas(p, t, di, dd);
    for (int l = 0; l < kLanes; ++l) {
      const Eigen::Vector3d x(p.x[l], p.y[l], p.z[l]);
      const FieldState s = f.evaluate(x, t[l]);
      const Eigen::Vector3d vk(v.x[l], v.y[l], v.z[l]);
      // Same formulas, different rounding order (no per-segment sqrt, own sincos): 1e-12 relative.
      const double scale = std::max(1e-12, s.velocity.norm());
      worst = std::max(worst, (vk - s.velocity).norm() / scale);
      EXPECT_NEAR(di[l], s.delta_inner, 1e-13);
      EXPECT_NEAR(dd[l], s.delta_outer, 1e-13);
      EXPECT_TRUE(vk.allFinite());
    }
  }
  EXPECT_LT(worst, 1e-11);
}

TEST(FieldKernel, RotationMatchesScalarField) {
  expect_parity(make_field(RigidMotion::rotation(Eigen::Vector3d(1, 0.2, 0), M_PI / 2, Eigen::Vector3d(0, 0, 2)), 2));
}

TEST(FieldKernel, TranslationMatchesScalarField) {
  expect_parity(make_field(RigidMotion::translation(Eigen::Vector3d(0, 0.8, 0.4), Eigen::Vector3d(0, 0, 3.4)), 2));
}

TEST(FieldKernel, GenericExponentAndManyPointsMatchScalarField) {
  expect_parity(make_field(RigidMotion::rotation(Eigen::Vector3d(0, 1, 0), 1.0, Eigen::Vector3d(0, 0, 2)), 3, 23));
  expect_parity(make_field(RigidMotion::rotation(Eigen::Vector3d(0, 1, 0), 1.0, Eigen::Vector3d(0, 0, 2)), 1, 5));
}

TEST(FieldKernel, PointsOnThePolygonGiveFiniteRigidVelocity) {
  const auto m = RigidMotion::rotation(Eigen::Vector3d::UnitX(), 1.0, Eigen::Vector3d(0, 0, 2));
  const DeformationField f = make_field(m, 2);
  const FieldKernel kernel(f);
  LanePoints p, v;
  LaneArray t;
  for (int l = 0; l < kLanes; ++l) {
    const Eigen::Vector3d q = f.inner().points()[l];
    p.x[l] = q.x(), p.y[l] = q.y(), p.z[l] = q.z(), t[l] = 0.0;
  }
  kernel.velocity(p, t, v);
  for (int l = 0; l < kLanes; ++l) {
    const Eigen::Vector3d x(p.x[l], p.y[l], p.z[l]);
    const Eigen::Vector3d rigid = 1.0 * Eigen::Vector3d::UnitX().cross(x - m.centre);
    EXPECT_LT((Eigen::Vector3d(v.x[l], v.y[l], v.z[l]) - rigid).norm(), 1e-14);
  }
}

TEST(FieldKernel, QuadraticTwistIsLeftToTheScalarPath) {
  const auto m = RigidMotion::rotation(Eigen::Vector3d::UnitZ(), 1.0, Eigen::Vector3d(0, 0, 2));
  const DeformationField f(PolygonDistance(ring(3.4, 8), 2), PolygonDistance(ring(0.6, 8), 2), BlendParams{},
                           m, MotionField::quadratic_twist(m, 1.4));
  EXPECT_FALSE(FieldKernel::supports(f));
  EXPECT_THROW(FieldKernel{f}, InvalidInput);
}

}  // namespace
}  // namespace vfsd
