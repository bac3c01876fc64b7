// Issue 5: the GLSL backend against the CPU deformer. Runs on whatever GL context the machine offers
// (OSMesa / EGL on llvmpipe in CI, EGL on a GPU); every GL test is skipped, with the reason, only
// when no context can be created at all.
#include "gpu/glsl_deformer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cmath>
#include <cstdlib>

#include "core/errors.h"
#include "core/source_tree.h"
#include "core/timer.h"
#include "deform/vfsd_deformer.h"
#include "gpu/gl_context.h"
#include "gpu/gl_program.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"
#include "support/gl.h"
#include "support/scenarios.h"

namespace vfsd::gpu {
namespace {

struct Parity {
  double max_diff = 0.0;  ///< max over vertices of |x_gpu − x_cpu|
  double diag = 0.0;
  DeformResult cpu, gpu;
};

Parity compare(const std::shared_ptr<Problem>& P, const GlslSettings& s, double amount = 1.0) {
  Parity p;
  // The CPU reference in double precision throughout (the default kernel sums distances in float).
  VfsdDeformer cpu({.kernel = KernelPath::Double});
  cpu.prepare(P);
  p.cpu = cpu.deform(amount);
  GlslDeformer gpu(s);
  gpu.prepare(P);
  p.gpu = gpu.deform(amount);
  p.diag = P->bbox_diagonal;
  p.max_diff = (p.gpu.positions - p.cpu.positions).rowwise().norm().maxCoeff();
  return p;
}

std::shared_ptr<Problem> box_problem() {
  return build_problem(load_scenario(source_tree(VFSD_SOURCE_DIR) + "/experiments/scenarios/box_bend90.json"));
}

struct ParityCase {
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
std::shared_ptr<Problem> cylinder_rk4() {
  return test::cylinder_problem({.integration = R"({"method":"rk4","steps":30})"});
}

const ParityCase kCases[] = {{"cylinder_bend90", &cylinder_bend},
                             {"box_bend90", &box_problem},
                             {"cylinder_translate", &cylinder_translate},
                             {"cylinder_twist_quadratic", &cylinder_twist},
                             {"cylinder_bend90_rk4", &cylinder_rk4}};

class GlslParity : public ::testing::TestWithParam<std::tuple<int, std::string>> {};

TEST_P(GlslParity, MatchesCpuDeformer) {
  REQUIRE_GL();
  const ParityCase& c = kCases[std::get<0>(GetParam())];
  const std::string precision = std::get<1>(GetParam());
  const auto P = c.problem();
  GlslSettings s;
  s.precision = precision;
  Parity p;
  try {
    p = compare(P, s);
  } catch (const BackendUnavailable& e) {
    if (precision == "double" && test::lacks_fp64(e))
      GTEST_SKIP() << e.what();
    throw;
  }
  const double tol = (precision == "double" ? 1e-9 : 1e-4) * p.diag;
  std::printf("[parity] %s %s: max |x_gpu - x_cpu| = %.3e (%.3e x bbox diagonal; bound %.0e); steps mean cpu %.3f "
              "gpu %.3f, rejected cpu %lld gpu %lld\n",
              c.name, precision.c_str(), p.max_diff, p.max_diff / p.diag, tol / p.diag,
              p.cpu.integration->steps_mean, p.gpu.integration->steps_mean, p.cpu.integration->rejected,
              p.gpu.integration->rejected);
  EXPECT_LT(p.max_diff, tol) << c.name << " " << precision;
  // H ∪ I and O ∪ Fx are computed on the CPU by the same code: bit-identical.
  for (int v = 0; v < P->rest.num_vertices(); ++v) {
    if (P->regions.labels[v] != Region::Support) {
      ASSERT_TRUE((p.gpu.positions.row(v).array() == p.cpu.positions.row(v).array()).all()) << "vertex " << v;
    }
  }
  ASSERT_TRUE(p.gpu.integration.has_value());
  EXPECT_EQ(p.gpu.integration->band_violations, 0);
  EXPECT_GT(p.gpu.integration->steps_mean, 0.0);
  EXPECT_NEAR(p.gpu.integration->steps_mean, p.cpu.integration->steps_mean, 0.5);
  if (precision == "double") {
    EXPECT_EQ(p.gpu.integration->steps_max, p.cpu.integration->steps_max);
  }
  ASSERT_EQ(p.gpu.normals.rows(), P->rest.num_vertices());
}

INSTANTIATE_TEST_SUITE_P(Scenarios, GlslParity,
                         ::testing::Combine(::testing::Range(0, static_cast<int>(std::size(kCases))),
                                            ::testing::Values(std::string("float"), std::string("double"))),
                         [](const auto& info) {
                           return std::string(kCases[std::get<0>(info.param)].name) + "_" + std::get<1>(info.param);
                         });

// Issue 20: the same scenes 1,000 bounding-box diagonals from the origin (along (1,1,1)/√3) hold the
// near-origin float bound of GlslParity, 1e-4 × diagonal: the shader works in a frame near the polygons
// (ShaderFrame), so absolute coordinates of ~1000 diagonals cost no digits. In absolute coordinates,
// float positions alone would carry a rounding of 1000 × 6e-8 = 6e-5 diagonals, and the distances to
// the polygons, formed from differences of such coordinates, lose that much again in every evaluation.
class GlslFarFromOrigin : public ::testing::TestWithParam<int> {};

TEST_P(GlslFarFromOrigin, HoldsTheNearOriginFloatBound) {
  REQUIRE_GL();
  const ParityCase& c = kCases[GetParam()];
  const auto near = c.problem();
  const Eigen::Vector3d offset = 1000.0 * near->bbox_diagonal * Eigen::Vector3d::Ones().normalized();
  const auto far = test::translated(*near, offset);
  GlslSettings s;  // float
  const Parity p = compare(far, s);
  const double tol = 1e-4 * p.diag;
  std::printf("[far] %s float at %.3g from the origin: max |x_gpu - x_cpu| = %.3e (%.3e x bbox diagonal; bound %.0e)\n",
              c.name, offset.norm(), p.max_diff, p.max_diff / p.diag, tol / p.diag);
  EXPECT_LT(p.max_diff, tol) << c.name;
  EXPECT_EQ(p.gpu.integration->band_violations, 0);
  EXPECT_NEAR(p.gpu.integration->steps_mean, p.cpu.integration->steps_mean, 0.5);
  // The CPU reference itself moves with the shape (double precision throughout).
  VfsdDeformer cpu_near({.kernel = KernelPath::Double});
  cpu_near.prepare(near);
  const Positions moved = cpu_near.deform(1.0).positions.rowwise() + offset.transpose();
  EXPECT_LT((moved - p.cpu.positions).rowwise().norm().maxCoeff(), 1e-9 * p.diag);
}

INSTANTIATE_TEST_SUITE_P(Scenarios, GlslFarFromOrigin, ::testing::Range(0, static_cast<int>(std::size(kCases))),
                         [](const auto& info) { return std::string(kCases[info.param].name); });

TEST(GlslDeformerTest, FrameSitsAtThePolygonsInPowersOfTwo) {
  REQUIRE_GL();
  const auto near = test::cylinder_problem();
  const Eigen::Vector3d offset(0.0, 0.0, -937.0);
  const auto far = test::translated(*near, offset);
  GlslDeformer gpu;
  gpu.prepare(far);
  const ShaderFrame& f = gpu.frame();
  const Eigen::Vector3d mid =
      0.5 * (far->boundaries.inner.barycenter() + far->boundaries.outer.barycenter());
  EXPECT_LT((f.origin - mid).norm(), 1e-9);
  EXPECT_EQ(std::exp2(std::round(std::log2(f.scale))), f.scale);
  double extent = 0.0;
  for (const auto* poly : {&far->boundaries.inner, &far->boundaries.outer})
    for (const auto& q : poly->points()) extent = std::max(extent, (q - mid).norm());
  EXPECT_GE(f.scale, extent);
  EXPECT_LT(f.scale, 2.0 * extent);
  const Eigen::Vector3d x = far->rest.V.row(0).transpose();
  EXPECT_LT((f.to_world(f.to_local(x)) - x).norm(), 1e-12 * x.norm());
}

TEST(GlContextFactory, UnknownNameListsTheValidOnes) {
  try {
    make_gl_context("vulkan");
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vulkan"), std::string::npos) << m;
    EXPECT_NE(m.find("auto"), std::string::npos) << m;
    for (const auto& n : gl_context_names()) EXPECT_NE(m.find(n), std::string::npos) << m;
  }
}

TEST(GlContextFactory, EnvironmentSelects) {
  setenv("VFSD_GL", "bogus", 1);
  EXPECT_THROW(make_gl_context(""), InvalidInput);
  unsetenv("VFSD_GL");
  for (const auto& name : gl_context_names()) {
    try {
      setenv("VFSD_GL", name.c_str(), 1);
      auto ctx = make_gl_context("");
      unsetenv("VFSD_GL");
      EXPECT_EQ(ctx->name(), name);
      EXPECT_FALSE(ctx->info().renderer.empty());
      EXPECT_GE(ctx->info().major * 10 + ctx->info().minor, 43);
      std::printf("[context] %s: %s | %s | %s\n", ctx->description().c_str(), ctx->info().renderer.c_str(),
                  ctx->info().version.c_str(), ctx->info().glsl_version.c_str());
    } catch (const BackendUnavailable& e) {
      unsetenv("VFSD_GL");
      std::printf("[context] %s unavailable: %s\n", name.c_str(), e.what());
    }
  }
}

TEST(GlslSettingsTest, InvalidPrecisionIsInvalidInput) {
  GlslSettings s;
  s.precision = "half";
  EXPECT_THROW(GlslDeformer{s}, InvalidInput);
  s.precision = "float";
  s.work_group_size = 0;
  EXPECT_THROW(GlslDeformer{s}, InvalidInput);
  s.work_group_size = 64;
  s.pass_steps = -1;
  EXPECT_THROW(GlslDeformer{s}, InvalidInput);
}

TEST(GlProgramTest, CompileErrorReportsTheLogWithLineNumbers) {
  REQUIRE_GL();
  auto ctx = make_gl_context("");
  const std::string body =
      "layout(local_size_x = 1) in;\n"
      "void main() {\n"
      "  float x = undefined_symbol_42;\n"
      "}\n";
  try {
    GlProgram program(ctx->gl(), "broken.comp", "#version 450 core\n", body);
    FAIL() << "a broken shader compiled";
  } catch (const GlShaderError& e) {
    const std::string m = e.what();
    std::printf("[shader error]\n%s\n", m.c_str());
    EXPECT_NE(m.find("broken.comp"), std::string::npos) << m;
    EXPECT_NE(m.find("compile error"), std::string::npos) << m;
    EXPECT_NE(e.log().find("undefined_symbol_42"), std::string::npos) << e.log();
    // The driver's log names line 3 of the body (the preamble is hidden behind #line 1), and the
    // message quotes that line.
    EXPECT_NE(m.find("  3 |   float x = undefined_symbol_42;"), std::string::npos) << m;
  }
}

TEST(GlProgramTest, ValidProgramBuilds) {
  REQUIRE_GL();
  auto ctx = make_gl_context("");
  GlProgram program(ctx->gl(), "ok.comp", "#version 450 core\n",
                    "layout(local_size_x = 1) in;\nlayout(std430, binding = 0) buffer B { float x[]; };\n"
                    "void main() { x[gl_GlobalInvocationID.x] += 1.0; }\n");
  EXPECT_NE(program.id(), 0u);
}

TEST(GlslDeformerTest, ReportsRendererAndTimingSplit) {
  REQUIRE_GL();
  const auto P = test::cylinder_problem();
  GlslDeformer gpu;
  gpu.prepare(P);
  gpu.deform(0.5);
  EXPECT_EQ(gpu.backend(), "glsl");
  EXPECT_EQ(gpu.method(), "vfsd");
  EXPECT_FALSE(gpu.renderer().empty());
  EXPECT_FALSE(gpu.gl_version().empty());
  bool has_renderer = false;
  for (const auto& [k, v] : gpu.backend_info()) has_renderer |= k == "gl_renderer" && v == gpu.renderer();
  EXPECT_TRUE(has_renderer);
  std::vector<std::string> keys;
  for (const auto& [k, v] : gpu.timing_split_ms()) {
    keys.push_back(k);
    EXPECT_GE(v, 0.0) << k;
  }
  for (const char* k : {"upload", "dispatch", "readback", "normals"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  EXPECT_GT(gpu.last_timing().dispatch, 0.0);
  EXPECT_EQ(gpu.last_chunks(), 1);
}

TEST(GlslDeformerTest, IdentityAmountLeavesTheMeshAlone) {
  REQUIRE_GL();
  const auto P = test::cylinder_problem();
  GlslDeformer gpu;
  gpu.prepare(P);
  const DeformResult r = gpu.deform(0.0);
  EXPECT_TRUE((r.positions.array() == P->rest.V.array()).all());
  EXPECT_EQ(r.integration->evaluations, 0);
}

TEST(GlslDeformerTest, FloatRefusesTolerancesBelowItsReach) {
  // kSingleMinTolerance: float path lines took 300 steps each at 1e-11 on this bend (17.9 at 1e-9).
  REQUIRE_GL();
  const auto P = test::cylinder_problem({.integration = R"({"method":"dopri5","tolerance":1e-11})"});
  GlslDeformer gpu;  // float
  try {
    gpu.prepare(P);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("use --precision double"), std::string::npos) << e.what();
  }
  GlslDeformer at_reach;
  EXPECT_NO_THROW(at_reach.prepare(test::cylinder_problem({.integration = R"({"method":"dopri5","tolerance":1e-10})"})));
}

TEST(GlslDeformerTest, StepBudgetFailureIsSolverFailure) {
  REQUIRE_GL();
  auto P = test::cylinder_problem();
  P->integration.max_steps = 2;
  GlslDeformer gpu;
  gpu.prepare(P);
  try {
    gpu.deform(1.0);
    FAIL() << "no exception";
  } catch (const SolverFailure& e) {
    EXPECT_NE(std::string(e.what()).find("more than 2 steps"), std::string::npos) << e.what();
  }
  VfsdDeformer cpu;
  cpu.prepare(P);
  EXPECT_THROW(cpu.deform(1.0), SolverFailure);
}

TEST(GlslDeformerTest, ProvidersAgree) {
  REQUIRE_GL();
  const auto P = test::cylinder_problem();
  std::vector<std::pair<std::string, Positions>> results;
  for (const auto& name : gl_context_names()) {
    GlslSettings s;
    s.context = name;
    try {
      GlslDeformer gpu(s);
      gpu.prepare(P);
      results.emplace_back(gpu.context_description(), gpu.deform(1.0).positions);
    } catch (const BackendUnavailable& e) {
      std::printf("[providers] %s unavailable: %s\n", name.c_str(), e.what());
    }
  }
  for (size_t i = 1; i < results.size(); ++i) {
    const double d = (results[i].second - results[0].second).rowwise().norm().maxCoeff();
    std::printf("[providers] %s vs %s: max diff %.3e\n", results[i].first.c_str(), results[0].first.c_str(), d);
    EXPECT_LT(d, 1e-4 * P->bbox_diagonal);
  }
}

// A 300k-vertex cylinder: several SSBO chunks and a 2-D grid (limits lowered through the settings),
// and, with two-vertex work groups on one chunk, more than 65535 groups (the llvmpipe limit in x).
TEST(GlslDeformerTest, ChunkedDispatchOn300kVertices) {
  REQUIRE_GL();
  test::CylinderCase c;
  c.segments = 500;
  c.rings = 600;
  std::string json = test::cylinder_json(c);
  const std::string key = "rings=600";
  json.replace(json.find(key), key.size(), "rings=600&cap_rings=0");
  const auto P = build_problem(parse_scenario(json, ""));
  ASSERT_GE(P->rest.num_vertices(), 300000);
  const int ns = P->regions.count(Region::Support);

  GlslSettings chunked;
  chunked.max_chunk_bytes = 1 << 20;  // 16384 float vertices per chunk (output and pass state: 4 vec4 each)
  chunked.max_groups_x = 1000;        // 1024 groups per chunk: a 1000 × 2 grid
  chunked.compute_normals = false;
  GlslDeformer a(chunked);
  a.prepare(P);
  Stopwatch w;
  const DeformResult ra = a.deform(1.0);
  const double ms_a = w.elapsed_ms();
  EXPECT_GE(a.last_chunks(), (ns + 65535) / 65536);
  EXPECT_GT(a.last_chunks(), 1);

  GlslSettings wide;
  wide.work_group_size = 2;  // ns/2 > 65535 groups in one chunk, so a 65535 × k grid
  wide.compute_normals = false;
  GlslDeformer b(wide);
  b.prepare(P);
  const DeformResult rb = b.deform(1.0);
  EXPECT_EQ(b.last_chunks(), 1);
  ASSERT_GT(ns / 2, 65535);

  VfsdDeformer cpu({.compute_normals = false});
  cpu.prepare(P);
  w.restart();
  const DeformResult rc = cpu.deform(1.0);
  const double ms_c = w.elapsed_ms();
  const double d_ab = (ra.positions - rb.positions).rowwise().norm().maxCoeff();
  const double d_ac = (ra.positions - rc.positions).rowwise().norm().maxCoeff();
  std::printf("[chunking] %d vertices, %d support: %d chunks / %d dispatches; chunked vs one-chunk %.3e, vs cpu %.3e "
              "(%.2e x diag); glsl %.0f ms, cpu %.0f ms\n",
              P->rest.num_vertices(), ns, a.last_chunks(), a.last_dispatches(), d_ab, d_ac, d_ac / P->bbox_diagonal,
              ms_a, ms_c);
  EXPECT_EQ(d_ab, 0.0);  // the same shader on the same inputs, however it is dispatched
  EXPECT_LT(d_ac, 1e-4 * P->bbox_diagonal);
  EXPECT_EQ(ra.integration->band_violations, 0);
}

// Passes (glsl_deformer.h): a path line continues in the next dispatch from the state it saved, in the
// shader's REAL, so where it is cut changes nothing, for DOPRI5 (state, FSAL stage, step, controller) and RK4
// (state, step index).
TEST(GlslPasses, SplittingPathLinesIntoPassesChangesNoBit) {
  REQUIRE_GL();
  for (const char* integration : {R"({"method":"dopri5","tolerance":1e-7})", R"({"method":"rk4","steps":30})"}) {
    const auto P = test::cylinder_problem({.integration = integration});
    for (const char* precision : {"float", "double"}) {
      GlslSettings s;
      s.precision = precision;
      DeformResult one, many;
      int passes = 0;
      try {
        GlslDeformer gpu(s);
        gpu.prepare(P);
        one = gpu.deform(1.0);
        EXPECT_EQ(gpu.last_passes(), 1) << precision;  // the cylinder's path lines take at most 30 steps
        s.pass_steps = 3;
        GlslDeformer cut(s);
        cut.prepare(P);
        many = cut.deform(1.0);
        passes = cut.last_passes();
      } catch (const BackendUnavailable& e) {
        if (std::string(precision) == "double" && test::lacks_fp64(e)) continue;
        throw;
      }
      EXPECT_GE(passes, 5) << integration << " " << precision;
      EXPECT_TRUE((one.positions.array() == many.positions.array()).all()) << integration << " " << precision;
      EXPECT_EQ(one.integration->rejected, many.integration->rejected) << integration << " " << precision;
      EXPECT_EQ(one.integration->steps_max, many.integration->steps_max) << integration << " " << precision;
    }
  }
}

// More steps than llvmpipe's loop budget allows one invocation: 2,000 RK4 steps of 4 right-hand sides over
// 16 segments are about 150,000 loop iterations. The cylinder with them and the CPU's result (double).
struct LongPathLines {
  std::shared_ptr<Problem> problem = test::cylinder_problem({.integration = R"({"method":"rk4","steps":2000})"});
  DeformResult cpu;
  LongPathLines() {
    VfsdDeformer d({.kernel = KernelPath::Double});
    d.prepare(problem);
    cpu = d.deform(1.0);
  }
  /// max_v |x_gpu − x_cpu| × 1/diagonal.
  double diff(const DeformResult& gpu) const {
    return (gpu.positions - cpu.positions).rowwise().norm().maxCoeff() / problem->bbox_diagonal;
  }
};

// Before the passes these path lines stopped where the budget ran out, with status "ok" (21-44 % of the
// diagonal away from the CPU at 400-2,000 steps).
TEST(GlslPasses, PathLinesBeyondTheLoopBudgetMatchTheCpu) {
  REQUIRE_GL();
  const LongPathLines L;
  for (const char* precision : {"float", "double"}) {
    GlslSettings s;
    s.precision = precision;
    DeformResult g;
    int passes = 0;
    try {
      GlslDeformer gpu(s);
      gpu.prepare(L.problem);
      g = gpu.deform(1.0);
      passes = gpu.last_passes();
    } catch (const BackendUnavailable& e) {
      if (std::string(precision) == "double" && test::lacks_fp64(e)) continue;
      throw;
    }
    const double diff = L.diff(g);
    std::printf("[passes] rk4 2000 %s: %d passes, max |x_gpu - x_cpu| = %.3e x diagonal\n", precision, passes, diff);
    EXPECT_GE(passes, 2) << precision;
    EXPECT_LT(diff, std::string(precision) == "double" ? 1e-9 : 1e-4) << precision;
  }
}

// With more steps per pass than the budget holds, the shader's sentinel finds the budget spent and the path
// lines repeat the pass with half the steps, until it fits (on a GPU without such a budget, one pass).
TEST(GlslPasses, ASpentLoopBudgetIsRetriedWithFewerSteps) {
  REQUIRE_GL();
  const LongPathLines L;
  GlslSettings s;
  s.pass_steps = 2000;
  GlslDeformer gpu(s);
  gpu.prepare(L.problem);
  const double diff = L.diff(gpu.deform(1.0));
  std::printf("[passes] %s: steps per pass 2000 -> %d, %d passes, max |x_gpu - x_cpu| = %.3e x diagonal\n",
              gpu.renderer().c_str(), gpu.pass_attempts(), gpu.last_passes(), diff);
  EXPECT_LT(diff, 1e-4);
  if (gpu.renderer().find("llvmpipe") != std::string::npos) {
    EXPECT_LT(gpu.pass_attempts(), 1000);  // 2,000 steps are about 150,000 loop iterations
    EXPECT_GE(gpu.last_passes(), 3);
  }
}

}  // namespace
}  // namespace vfsd::gpu

// Line-buffered stdout: a crash in a driver must not swallow the output (docs/baselines.md §3).
static const bool kLineBuffered = [] { return std::setvbuf(stdout, nullptr, _IOLBF, 0) == 0; }();
