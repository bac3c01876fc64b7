// The vectorised field kernel against the scalar DeformationField (issue 8: no accuracy traded silently).
#include "field/field_kernel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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
    for (int l = 0; l < kLanes; ++l) x[l] = rep < 2 ? (l - kLanes / 2) * M_PI / 4 : u(rng);
    lane_sincos(x, s, c);
    for (int l = 0; l < kLanes; ++l) {
      EXPECT_NEAR(s[l], std::sin(x[l]), 1e-15) << x[l];
      EXPECT_NEAR(c[l], std::cos(x[l]), 1e-15) << x[l];
    }
  }
}

// Same formulas, different rounding order (no per-segment sqrt, own sincos): 1e-11 relative in double.
// Single-precision segment sums: the distances carry float rounding of positions relative to the polygon
// (about 1e-7 of its extent) and of sums of up to 50 terms: δ within 1e-6 and v within 2e-6 of the
// field's largest speed over the samples (measured 1.2e-7 and 2.4e-7; relative to |v| itself the
// difference reaches 9e-5 where v nearly cancels).
bool is_single(const FieldKernel& k) {
  return k.code() == KernelCode::SimdSingle || k.code() == KernelCode::Avx512Single;
}

void expect_parity_on(const DeformationField& f, KernelPath path, std::string_view target = {}) {
  const FieldKernel kernel(f, path, target);
  SCOPED_TRACE(kernel.code_name());
  const bool single = is_single(kernel);
  const double delta_tol = single ? 1e-6 : 1e-13, velocity_tol = single ? 2e-6 : 1e-11;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.2, 1.2), z(0.0, 4.0), t01(0.0, 1.0);
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> v_pairs;  // (kernel, scalar)
  double worst_delta = 0, v_max = 0;
  for (int rep = 0; rep < 500; ++rep) {
    LanePoints p, v;
    LaneArray t;
    for (int l = 0; l < kLanes; ++l) p.x[l] = u(rng), p.y[l] = u(rng), p.z[l] = z(rng), t[l] = t01(rng);
    LaneArray di, dd;
    kernel.velocity(p, t, v, &di, &dd);
    for (int l = 0; l < kLanes; ++l) {
      const FieldState s = f.evaluate(Eigen::Vector3d(p.x[l], p.y[l], p.z[l]), t[l]);
      const Eigen::Vector3d vk(v.x[l], v.y[l], v.z[l]);
      EXPECT_TRUE(vk.allFinite());
      v_pairs.emplace_back(vk, s.velocity);
      v_max = std::max(v_max, s.velocity.norm());
      worst_delta = std::max({worst_delta, std::abs(di[l] - s.delta_inner), std::abs(dd[l] - s.delta_outer)});
    }
  }
  double worst = 0;
  for (const auto& [vk, vs] : v_pairs) {
    const double scale = single ? std::max(vs.norm(), v_max) : std::max(1e-12, vs.norm());
    worst = std::max(worst, (vk - vs).norm() / scale);
  }
  EXPECT_LT(worst_delta, delta_tol);
  EXPECT_LT(worst, velocity_tol);
  std::printf("  %s: worst |Δv| %.3g (of %s), worst |Δδ| %.3g\n", kernel.code_name().c_str(), worst,
              single ? "max |v|" : "|v|", worst_delta);
}

// The SIMD targets to check: every compiled Highway target this CPU runs (the dispatch test of issue
// 21: each must give the scalar field's result within the bound of its precision) and the hand-written
// AVX-512 loop where the CPU has AVX-512.
bool avx512_cpu() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#else
  return false;
#endif
}

std::vector<std::string> targets_here() {
  std::vector<std::string> t = field_kernel_simd_targets();
#if defined(__x86_64__)
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq")) t.emplace_back(kAvx512IntrinsicsTarget);
#endif
  return t;
}

// Every code path: both precisions on every SIMD target, and the portable loop.
void expect_parity(const DeformationField& f) {
  if (f.inner().k() != 2) {
    // Only k = 2 has SIMD loops: every path runs the portable code (CodeChoice checks that).
    expect_parity_on(f, KernelPath::Fastest);
    expect_parity_on(f, KernelPath::Portable);
    return;
  }
  for (const std::string& target : targets_here()) {
    expect_parity_on(f, KernelPath::Fastest, target);
    expect_parity_on(f, KernelPath::Double, target);
  }
  expect_parity_on(f, KernelPath::Portable);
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
  // k = 2 with unequal polygons exercises the single-precision loop's remainder segments.
  expect_parity(DeformationField(PolygonDistance(ring(3.4, 23), 2), PolygonDistance(ring(0.6, 17), 2),
                                 BlendParams{0.1, 0.12, 2.0, 1.0},
                                 RigidMotion::rotation(Eigen::Vector3d(0, 1, 0), 1.0, Eigen::Vector3d(0, 0, 2)),
                                 MotionField::from_motion(RigidMotion::rotation(Eigen::Vector3d(0, 1, 0), 1.0,
                                                                                Eigen::Vector3d(0, 0, 2)))));
}

TEST(FieldKernel, PointsOnThePolygonGiveFiniteRigidVelocity) {
  // Points exactly on a polygon make some |r|² zero; the explicit loops divide there unmasked and must
  // discard those lanes' sums (d = 0, ∇d = 0): rigid motion on the inner polygon, none on the outer one.
  const auto m = RigidMotion::rotation(Eigen::Vector3d::UnitX(), 1.0, Eigen::Vector3d(0, 0, 2));
  const DeformationField f = make_field(m, 2);
  std::vector<std::pair<KernelPath, std::string>> codes{{KernelPath::Portable, ""}};
  for (const std::string& target : targets_here())
    for (KernelPath path : {KernelPath::Fastest, KernelPath::Double}) codes.emplace_back(path, target);
  for (const auto& [path, target] : codes) {
    const FieldKernel kernel(f, path, target);
    SCOPED_TRACE(kernel.code_name());
    for (const bool inner : {true, false}) {
      const PolygonDistance& poly = inner ? f.inner() : f.outer();
      LanePoints p, v;
      LaneArray t, di, dd;
      for (int l = 0; l < kLanes; ++l) {
        const Eigen::Vector3d q = poly.points()[l % poly.points().size()];
        p.x[l] = q.x(), p.y[l] = q.y(), p.z[l] = q.z(), t[l] = 0.0;
      }
      kernel.velocity(p, t, v, &di, &dd);
      for (int l = 0; l < kLanes; ++l) {
        const Eigen::Vector3d x(p.x[l], p.y[l], p.z[l]);
        const Eigen::Vector3d expected =
            inner ? Eigen::Vector3d(1.0 * Eigen::Vector3d::UnitX().cross(x - m.centre)) : Eigen::Vector3d::Zero();
        EXPECT_LT((Eigen::Vector3d(v.x[l], v.y[l], v.z[l]) - expected).norm(), 1e-14) << "inner " << inner;
        EXPECT_EQ(inner ? di[l] : dd[l], -(inner ? f.params().t_inner : f.params().t_outer)) << "inner " << inner;
      }
    }
  }
}

TEST(FieldKernel, CodeChoice) {
  if (std::getenv("VFSD_SIMD_TARGET")) GTEST_SKIP() << "VFSD_SIMD_TARGET is set: the default choice is not checked";
  const auto m = RigidMotion::rotation(Eigen::Vector3d::UnitX(), 1.0, Eigen::Vector3d(0, 0, 2));
  const FieldKernel portable(make_field(m, 2), KernelPath::Portable), k3(make_field(m, 3));
  EXPECT_EQ(portable.code(), KernelCode::Portable);
  EXPECT_EQ(portable.code_name(), "portable");
  EXPECT_EQ(k3.code(), KernelCode::Portable);
  // k = 2 runs the SIMD loop of the best target this CPU runs, in float where the thresholds allow.
  const std::vector<std::string> targets = field_kernel_simd_targets();
  ASSERT_FALSE(targets.empty());
  const FieldKernel fastest(make_field(m, 2)), dbl(make_field(m, 2), KernelPath::Double);
  // Thresholds below 1e-3 of the polygon's extent (≈ 2 here): float would not resolve them; double it is.
  const DeformationField thin(PolygonDistance(ring(3.4, 8), 2), PolygonDistance(ring(0.6, 8), 2),
                              BlendParams{1e-3, 0.12, 2.0, 1.0}, m, MotionField::from_motion(m));
  if (avx512_cpu()) {
    // On AVX-512 the hand-written loops run (measurably faster than Highway's, same bits).
    EXPECT_EQ(fastest.code(), KernelCode::Avx512Single);
    EXPECT_EQ(fastest.code_name(), std::string(kAvx512IntrinsicsTarget) + "-single");
    EXPECT_EQ(dbl.code(), KernelCode::Avx512Double);
    EXPECT_EQ(dbl.code_name(), std::string(kAvx512IntrinsicsTarget) + "-double");
    EXPECT_EQ(FieldKernel(thin).code(), KernelCode::Avx512Double);
  } else {
    EXPECT_EQ(fastest.code(), KernelCode::SimdSingle);
    EXPECT_EQ(fastest.code_name(), targets.front() + "-single");
    EXPECT_EQ(dbl.code(), KernelCode::SimdDouble);
    EXPECT_EQ(dbl.code_name(), targets.front() + "-double");
    EXPECT_EQ(FieldKernel(thin).code(), KernelCode::SimdDouble);
  }
  // A named target is that target; one that is not compiled or not supported is a one-line error.
  EXPECT_EQ(FieldKernel(make_field(m, 2), KernelPath::Fastest, targets.back()).code_name(), targets.back() + "-single");
  EXPECT_THROW(FieldKernel(make_field(m, 2), KernelPath::Fastest, "no-such-target"), InvalidInput);
#if defined(__x86_64__)
  // Highway's portable fallback (SCALAR or EMU128) is compiled into every x86-64 build.
  EXPECT_TRUE(targets.back() == "scalar" || targets.back() == "emu128") << targets.back();
#endif
}

// VFSD_SIMD_TARGET caps the dispatch (emulating a smaller CPU); unknown names are rejected by name.
TEST(FieldKernel, EnvironmentCapsTheTarget) {
  const auto m = RigidMotion::rotation(Eigen::Vector3d::UnitX(), 1.0, Eigen::Vector3d(0, 0, 2));
  const std::vector<std::string> targets = field_kernel_simd_targets();
  struct Restore {
    const char* env = std::getenv("VFSD_SIMD_TARGET");
    std::string saved = env ? env : "";
    bool had = env != nullptr;
    ~Restore() {
      if (had) setenv("VFSD_SIMD_TARGET", saved.c_str(), 1);
      else unsetenv("VFSD_SIMD_TARGET");
    }
  } restore;
  for (const std::string& t : targets) {
    setenv("VFSD_SIMD_TARGET", t.c_str(), 1);
    const std::string expected = t == "avx3" && avx512_cpu() ? std::string(kAvx512IntrinsicsTarget) : t;
    EXPECT_EQ(FieldKernel(make_field(m, 2), KernelPath::Double).code_name(), expected + "-double");
    EXPECT_EQ(FieldKernel(make_field(m, 2)).code_name(), expected + "-single");
  }
  setenv("VFSD_SIMD_TARGET", "avx9000", 1);
  try {
    FieldKernel k(make_field(m, 2));
    ADD_FAILURE() << "an unknown VFSD_SIMD_TARGET was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("avx9000"), std::string::npos) << e.what();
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
