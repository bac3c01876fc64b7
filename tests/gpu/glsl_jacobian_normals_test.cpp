// Issue 18 part 3: Jacobian normals on the GLSL backend (GlslDeformer::jacobian_normals, the JACOBIAN variant of
// shaders/vfsd.comp) against the CPU's (deform/jacobian_normals.h, double precision throughout). Every GL test is
// skipped, with the reason, when no GL context can be created.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/errors.h"
#include "deform/jacobian_normals.h"
#include "gpu/gl_context.h"
#include "gpu/glsl_deformer.h"
#include "support/gl.h"
#include "support/scenarios.h"

namespace vfsd::gpu {
namespace {

/// Max and 95th percentile of the per-vertex angle between two normal fields, and the largest relative
/// difference ‖F_a − F_b‖/‖F_b‖ of the gradients, over the support vertices.
struct Agreement {
  double angle_max = 0.0, angle_p95 = 0.0, gradient_max = 0.0, det_dev = 0.0;
  int support = 0;
};

Agreement agreement(const Problem& P, const JacobianNormals& gpu, const JacobianNormals& cpu) {
  Agreement a;
  const std::vector<double> angle = normal_angles(gpu.normals, cpu.normals);
  std::vector<double> s;
  for (int v = 0; v < P.rest.num_vertices(); ++v) {
    const std::size_t i = static_cast<std::size_t>(v);
    if (P.regions.labels[i] != Region::Support) {
      // H ∪ I and O ∪ Fx are the same closed form on both backends.
      EXPECT_TRUE(gpu.gradients[i] == cpu.gradients[i]) << "vertex " << v;
      continue;
    }
    s.push_back(angle[i]);
    a.gradient_max = std::max(a.gradient_max, (gpu.gradients[i] - cpu.gradients[i]).norm() / cpu.gradients[i].norm());
    a.det_dev = std::max(a.det_dev, std::abs(gpu.gradients[i].determinant() - 1.0));
  }
  a.support = static_cast<int>(s.size());
  if (!s.empty()) {
    std::sort(s.begin(), s.end());
    a.angle_max = s.back();
    a.angle_p95 = s[static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(s.size()))) - 1];
  }
  return a;
}

/// The GLSL Jacobian normals of `P` at λ = 1; false (skip) where double precision lacks fp64.
bool glsl_normals(const std::shared_ptr<Problem>& P, const std::string& precision, JacobianNormals& out,
                  std::string& skip, int* passes = nullptr) {
  GlslSettings s;
  s.precision = precision;
  try {
    GlslDeformer gpu(s);
    gpu.prepare(P);
    out = gpu.jacobian_normals(1.0);
    if (passes) *passes = gpu.last_jacobian_passes();
  } catch (const BackendUnavailable& e) {
    if (precision == "double" && test::lacks_fp64(e)) {
      skip = e.what();
      return false;
    }
    throw;
  }
  return true;
}

struct Case {
  const char* name;
  std::shared_ptr<Problem> (*problem)();
};

std::shared_ptr<Problem> cylinder_bend() { return test::cylinder_problem(); }
std::shared_ptr<Problem> cylinder_translate() {
  return test::cylinder_problem({.motion = R"({"type":"translate","offset":[0,0.8,0.4]})"});
}
std::shared_ptr<Problem> cylinder_twist() {
  return test::cylinder_problem({.motion = R"({"type":"twist","angle_deg":60,"field":"quadratic"})"});
}
const Case kCases[] = {{"cylinder_bend90", &cylinder_bend},
                       {"cylinder_translate", &cylinder_translate},
                       {"cylinder_twist_quadratic", &cylinder_twist}};

// The bound is set by F's integration error, not by the backend's precision: at the default tolerance (1e-7)
// the CPU's own F changes by up to 4.4e-5 when the shape is moved 1000 diagonals (GlslJacobianFarFromOrigin),
// i.e. under rounding-level perturbations that flip an accepted/rejected step, and it shrinks with the
// tolerance (4.4e-7 at 1e-9). Double GLSL follows the CPU's step sequence (same vertex: F to 7e-12) except where
// such a flip happens; float adds its rounding. Measured on llvmpipe: normal angle max 1.8e-5 rad (double) to
// 3.5e-5 rad (float), F to 1.6e-5 (double) and 7.8e-5 (float, twist) relative; bounds 1e-4 rad and 2e-4.
class GlslJacobianNormals : public ::testing::TestWithParam<std::tuple<int, std::string>> {};

TEST_P(GlslJacobianNormals, AgreeWithTheCpu) {
  REQUIRE_GL();
  const Case& c = kCases[std::get<0>(GetParam())];
  const std::string precision = std::get<1>(GetParam());
  const auto P = c.problem();
  JacobianNormals gpu;
  std::string skip;
  int passes = 0;
  if (!glsl_normals(P, precision, gpu, skip, &passes)) GTEST_SKIP() << skip;
  const JacobianNormals cpu = jacobian_normals(*P, 1.0);
  ASSERT_EQ(gpu.normals.rows(), P->rest.num_vertices());
  ASSERT_EQ(gpu.gradients.size(), cpu.gradients.size());
  const Agreement a = agreement(*P, gpu, cpu);
  const double bound = 1e-4;
  std::printf("[jacobian] %s %s: %d support vertices, angle gpu-cpu max %.3e rad, p95 %.3e rad; max |F_gpu - F_cpu|/|F_cpu| "
              "%.3e; max |det F_gpu - 1| %.3e; passes %d; ms gpu %.1f cpu %.1f\n",
              c.name, precision.c_str(), a.support, a.angle_max, a.angle_p95, a.gradient_max, a.det_dev, passes, gpu.ms,
              cpu.ms);
  ASSERT_GT(a.support, 0);
  EXPECT_LT(a.angle_max, bound) << c.name << " " << precision;
  EXPECT_LT(a.gradient_max, 2 * bound) << c.name << " " << precision;
  EXPECT_LT(a.det_dev, precision == "double" ? 1e-6 : 1e-4);  // divergence-free flow, up to the integrator
  for (int v = 0; v < gpu.normals.rows(); ++v) ASSERT_TRUE(gpu.normals.row(v).allFinite()) << v;
}

INSTANTIATE_TEST_SUITE_P(Scenarios, GlslJacobianNormals,
                         ::testing::Combine(::testing::Range(0, static_cast<int>(std::size(kCases))),
                                            ::testing::Values(std::string("float"), std::string("double"))),
                         [](const auto& info) {
                           return std::string(kCases[std::get<0>(info.param)].name) + "_" + std::get<1>(info.param);
                         });

// 1,000 bounding-box diagonals from the origin (as GlslFarFromOrigin): the frame keeps float's digits, so the
// near-origin float bound holds; F itself does not change under the translation (CPU, double).
class GlslJacobianFarFromOrigin : public ::testing::TestWithParam<int> {};

TEST_P(GlslJacobianFarFromOrigin, HoldsTheNearOriginFloatBound) {
  REQUIRE_GL();
  const Case& c = kCases[GetParam()];
  const auto near = c.problem();
  const Eigen::Vector3d offset = 1000.0 * near->bbox_diagonal * Eigen::Vector3d::Ones().normalized();
  const auto far = test::translated(*near, offset);
  JacobianNormals gpu;
  std::string skip;
  ASSERT_TRUE(glsl_normals(far, "float", gpu, skip));
  const JacobianNormals cpu = jacobian_normals(*far, 1.0);
  const Agreement a = agreement(*far, gpu, cpu);
  std::printf("[jacobian far] %s float at %.3g from the origin: angle gpu-cpu max %.3e rad, p95 %.3e rad; max "
              "|F_gpu - F_cpu|/|F_cpu| %.3e\n",
              c.name, offset.norm(), a.angle_max, a.angle_p95, a.gradient_max);
  EXPECT_LT(a.angle_max, 1e-4) << c.name;
  EXPECT_LT(a.gradient_max, 2e-4) << c.name;
  // The CPU's F (double) moves with the shape up to the integration noise the bounds above allow for.
  const JacobianNormals cpu_near = jacobian_normals(*near, 1.0);
  double worst = 0.0;
  for (std::size_t v = 0; v < cpu.gradients.size(); ++v)
    worst = std::max(worst, (cpu.gradients[v] - cpu_near.gradients[v]).norm() / cpu_near.gradients[v].norm());
  std::printf("[jacobian far] %s: cpu near vs far max |dF|/|F| %.3e\n", c.name, worst);
  EXPECT_LT(worst, 2e-4) << "the CPU's F moves with the shape";
}

INSTANTIATE_TEST_SUITE_P(Scenarios, GlslJacobianFarFromOrigin, ::testing::Values(0, 1),
                         [](const auto& info) { return std::string(kCases[info.param].name); });

// Analytic: in the inner tube b = 1 and the flow is T_t itself, so the integrated F is R (the CPU's
// FlowInTheInnerTubeTransportsTheCylinderNormalByTheRotation, here through the shader): the inner band
// relabelled as support is integrated by the variational equation instead of taking R in closed form.
TEST(GlslJacobianNormalsTest, InnerTubeFlowGivesTheRotation) {
  REQUIRE_GL();
  const auto base = test::cylinder_problem();
  auto P = std::make_shared<Problem>(*base);
  int relabelled = 0;
  for (auto& l : P->regions.labels)
    if (l == Region::InnerBand) {
      l = Region::Support;
      ++relabelled;
    }
  ASSERT_GT(relabelled, 10);
  GlslDeformer gpu;
  gpu.prepare(P);
  const JacobianNormals j = gpu.jacobian_normals(1.0);
  const Eigen::Matrix3d R = P->motion.rotation_at(1.0);
  double worst = 0.0;
  for (int v = 0; v < P->rest.num_vertices(); ++v)
    if (base->regions.labels[static_cast<std::size_t>(v)] == Region::InnerBand)
      worst = std::max(worst, (j.gradients[static_cast<std::size_t>(v)] - R).norm());
  std::printf("[jacobian inner tube] %d vertices: max |F_gpu - R| = %.3e\n", relabelled, worst);
  EXPECT_LT(worst, 1e-5);  // float: the rotation integrated over t in steps, ~10 float ulps per entry
}

// At tolerance 1e-10 about a tenth of the cylinder's path lines take more steps than llvmpipe's loop budget
// allows one invocation (65,535 iterations of all loops together): before the passes of vfsd.comp they ended
// where the budget ran out (68 of 816 up to 0.34 of the diagonal away, with status "ok"; a CPU fallback hid
// it). Now every path line finishes on the GPU, in as many passes as it needs.
TEST(GlslJacobianNormalsTest, TightTolerancesAgreeWithTheCpuOnTheGpuAlone) {
  REQUIRE_GL();
  const auto P = test::cylinder_problem({.integration = R"({"method":"dopri5","tolerance":1e-10})"});
  P->integration.h_min = 1e-12;
  P->integration.max_steps = 1000000;
  JacobianNormals gpu;
  std::string skip;
  int passes = 0;
  if (!glsl_normals(P, "double", gpu, skip, &passes)) GTEST_SKIP() << skip;
  const Agreement a = agreement(*P, gpu, jacobian_normals(*P, 1.0));
  std::printf("[jacobian 1e-10] double: angle gpu-cpu max %.3e rad, F %.3e relative; %d passes, %d support\n",
              a.angle_max, a.gradient_max, passes, a.support);
  EXPECT_LT(a.angle_max, 1e-6);
  EXPECT_LT(a.gradient_max, 1e-6);
  EXPECT_LT(a.det_dev, 1e-6);
}

// The JACOBIAN variant saves its 4x3 state and FSAL stage between passes: F is bit-identical however the
// path lines are cut.
TEST(GlslJacobianNormalsTest, PassesChangeNoBitOfTheGradients) {
  REQUIRE_GL();
  const auto P = test::cylinder_problem();
  GlslSettings s;
  GlslDeformer one(s);
  one.prepare(P);
  const JacobianNormals a = one.jacobian_normals(1.0);
  EXPECT_EQ(one.last_jacobian_passes(), 1);
  s.pass_steps = 3;
  GlslDeformer cut(s);
  cut.prepare(P);
  const JacobianNormals b = cut.jacobian_normals(1.0);
  EXPECT_GE(cut.last_jacobian_passes(), 5);
  ASSERT_EQ(a.gradients.size(), b.gradients.size());
  for (std::size_t v = 0; v < a.gradients.size(); ++v) ASSERT_TRUE(a.gradients[v] == b.gradients[v]) << "vertex " << v;
}

TEST(GlslJacobianNormalsTest, IdentityAmountGivesTheRestNormals) {
  REQUIRE_GL();
  const auto P = test::cylinder_problem();
  GlslDeformer gpu;
  gpu.prepare(P);
  const JacobianNormals j = gpu.jacobian_normals(0.0);
  const Positions rest = vertex_normals(P->rest.V, P->rest.F);
  EXPECT_TRUE((j.normals.array() == transport_normals(j.gradients, rest).array()).all());
  for (const auto& F : j.gradients) ASSERT_TRUE(F == Eigen::Matrix3d::Identity());
}

TEST(GlslJacobianNormalsTest, BeforePrepareIsInvalidInput) {
  REQUIRE_GL();
  GlslDeformer gpu;
  EXPECT_THROW(gpu.jacobian_normals(1.0), InvalidInput);
}

// Through the Deformer interface (what `vfsd deform --jacobian-normals` calls): the GLSL deformer answers
// itself, and the amount is the one asked for.
TEST(GlslJacobianNormalsTest, DeformerInterfaceAnswersOnTheBackend) {
  REQUIRE_GL();
  const auto P = test::cylinder_problem();
  GlslDeformer gpu;
  gpu.prepare(P);
  Deformer& d = gpu;
  const std::optional<JacobianNormals> j = d.backend_jacobian_normals(0.5);
  ASSERT_TRUE(j.has_value());
  const JacobianNormals cpu = jacobian_normals(*P, 0.5);
  EXPECT_LT(agreement(*P, *j, cpu).angle_max, 1e-4);
  const GlslJacobianTiming& t = gpu.last_jacobian_timing();
  std::printf("[jacobian timing] compile %.1f ms, dispatch %.1f ms, readback %.2f ms, transport %.2f ms\n",
              t.compile, t.dispatch, t.readback, t.transport);
  EXPECT_GT(t.dispatch, 0.0);
  EXPECT_GT(t.compile, 0.0);  // the first call builds the JACOBIAN variant
  gpu.jacobian_normals(0.5);
  EXPECT_EQ(gpu.last_jacobian_timing().compile, 0.0);  // and later calls reuse it
}

}  // namespace
}  // namespace vfsd::gpu
