// VFSD benchmarks (issue 6, docs/design.md "Code conventions" R11), phases separated:
//   BM_FieldVelocity/<points>      one field evaluation v(x,t) vs boundary points per polygon (8, 16, 23, 32)
//   BM_FieldJacobian/<points>      J_v(x,t), same sweep
//   BM_PathLine/<points>           one DOPRI5 path line of a support vertex, t: 0 → 1
//   BM_Deform/<scenario>           a whole deformation (prepare once outside the loop), all threads;
//                                  counter vertices/s counts every mesh vertex, as the paper does
//   BM_Prepare/<scenario>          Deformer::prepare
// Context: build type and git SHA (benchmark::AddCustomContext). Run: scripts/bench.sh
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>

#include "core/source_tree.h"
#include "deform/integrator.h"
#include "deform/vfsd_deformer.h"
#include "field/deformation_field.h"
#include "field/motion_fields.h"
#include "scenario/paper_cylinder.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

#ifndef VFSD_BENCH_BUILD_TYPE
#define VFSD_BENCH_BUILD_TYPE "unknown"
#endif
#ifndef VFSD_BENCH_GIT_SHA
#define VFSD_BENCH_GIT_SHA "unknown"
#endif
#ifndef VFSD_SOURCE_DIR
#define VFSD_SOURCE_DIR "."
#endif

namespace {

using namespace vfsd;

/// The paper-style cylinder (R 1, height 4) bent 90° with n-point polygons at z 3.4 and 0.6.
const Problem& cylinder_problem(int points) {
  static std::map<int, std::shared_ptr<Problem>> cache;
  auto& p = cache[points];
  if (!p) {
    PaperCylinder c;  // scenario/paper_cylinder.h, bent 90° about x
    c.segments = 64;
    c.rings = 80;
    c.inner_points = ring_points(3.4, points);
    c.outer_points = ring_points(0.6, points);
    p = build_problem(parse_scenario(paper_cylinder_json(c), ""));
  }
  return *p;
}

DeformationField field_of(const Problem& P) {
  return DeformationField(P.boundaries.inner, P.boundaries.outer, P.boundaries.params, P.motion,
                          MotionField::from_motion(P.motion));
}

/// Sample points of the support region (where the field is non-trivial).
std::vector<Eigen::Vector3d> support_points(const Problem& P) {
  std::vector<Eigen::Vector3d> pts;
  for (int v = 0; v < P.rest.num_vertices(); ++v)
    if (P.regions.labels[static_cast<std::size_t>(v)] == Region::Support) pts.push_back(P.rest.V.row(v).transpose());
  return pts;
}

void BM_FieldVelocity(benchmark::State& state) {
  const Problem& P = cylinder_problem(static_cast<int>(state.range(0)));
  const DeformationField field = field_of(P);
  const auto pts = support_points(P);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(field.velocity(pts[i], 0.5));
    i = (i + 1) % pts.size();
  }
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["boundary_points"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_FieldVelocity)->Arg(8)->Arg(16)->Arg(23)->Arg(32);

void BM_FieldJacobian(benchmark::State& state) {
  const Problem& P = cylinder_problem(static_cast<int>(state.range(0)));
  const DeformationField field = field_of(P);
  const auto pts = support_points(P);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(field.jacobian(pts[i], 0.5));
    i = (i + 1) % pts.size();
  }
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FieldJacobian)->Arg(8)->Arg(23);

void BM_PathLine(benchmark::State& state) {
  const Problem& P = cylinder_problem(static_cast<int>(state.range(0)));
  const DeformationField field = field_of(P);
  const auto pts = support_points(P);
  const auto velocity = [&field](const Eigen::Vector3d& x, double t) { return field.velocity(x, t); };
  std::size_t i = 0;
  long long evals = 0;
  for (auto _ : state) {
    PathStats st;
    benchmark::DoNotOptimize(integrate_dopri5(velocity, pts[i], 0.0, 1.0, P.integration, &st));
    evals += st.evaluations;
    i = (i + 1) % pts.size();
  }
  state.counters["lines/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["evaluations/line"] = static_cast<double>(evals) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_PathLine)->Arg(8)->Arg(23)->Unit(benchmark::kMicrosecond);

/// The default scenarios of experiments/scenarios/.
std::shared_ptr<Problem> scenario_problem(const std::string& name) {
  static std::map<std::string, std::shared_ptr<Problem>> cache;
  auto& p = cache[name];
  if (!p) p = build_problem(load_scenario(std::filesystem::path(source_tree(VFSD_SOURCE_DIR)) / "experiments/scenarios" / (name + ".json")));
  return p;
}

void deform_bench(benchmark::State& state, const std::string& name, bool normals) {
  const auto P = scenario_problem(name);
  VfsdDeformer d(VfsdSettings{.threads = 0, .preflight = false, .compute_normals = normals});
  d.prepare(P);
  double integration_ms = 0, normals_ms = 0;
  for (auto _ : state) {
    DeformResult r = d.deform(1.0);
    integration_ms += r.deform_ms;
    normals_ms += r.normals_ms;
    benchmark::DoNotOptimize(r.positions.data());
  }
  const double V = static_cast<double>(P->rest.num_vertices()), n = static_cast<double>(state.iterations());
  state.counters["vertices"] = V;
  state.counters["vertices/s"] = benchmark::Counter(V * n, benchmark::Counter::kIsRate);
  state.counters["v/s_integration"] = V * n * 1000.0 / integration_ms;
  if (normals) state.counters["v/s_integration+normals"] = V * n * 1000.0 / (integration_ms + normals_ms);
}

void BM_Prepare(benchmark::State& state, const std::string& name) {
  const auto P = scenario_problem(name);
  for (auto _ : state) {
    VfsdDeformer d;
    d.prepare(P);
    benchmark::DoNotOptimize(&d);
  }
}

const bool registered = [] {
  for (const std::string name : {"cylinder_bend90", "box_bend90", "table1_box"}) {
    benchmark::RegisterBenchmark(("BM_Deform/" + name).c_str(), [name](benchmark::State& s) { deform_bench(s, name, true); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("BM_DeformNoNormals/" + name).c_str(), [name](benchmark::State& s) { deform_bench(s, name, false); })
        ->Unit(benchmark::kMillisecond)->UseRealTime();
    benchmark::RegisterBenchmark(("BM_Prepare/" + name).c_str(), [name](benchmark::State& s) { BM_Prepare(s, name); })
        ->Unit(benchmark::kMillisecond);
  }
  benchmark::AddCustomContext("vfsd_build_type", VFSD_BENCH_BUILD_TYPE);
  benchmark::AddCustomContext("vfsd_git_sha", VFSD_BENCH_GIT_SHA);
  return true;
}();

}  // namespace
