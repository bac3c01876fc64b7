// GLSL backend next to the CPU backend on the same scenarios (issue 5, STYLE R11).
//   BM_VfsdDeform/<scenario>/<backend>   backend: cpu | glsl_float | glsl_double
// Manual time = DeformResult::deform_ms (the per-frame integration work: for the GLSL backend the
// parameter upload, the dispatches until glFinish and the readback; normals are off for both), so the
// vertices/s counters compare like with like. GPU-only time from GL_TIME_ELAPSED queries is reported
// as the counter dispatch_gpu_ms. llvmpipe is a CPU renderer: there, the CPU/GLSL ratio is what counts.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "core/errors.h"
#include "core/source_tree.h"
#include "deform/vfsd_deformer.h"
#include "gpu/glsl_deformer.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace {

using namespace vfsd;

struct ScenarioCase {
  const char* name;
  const char* file;      // experiments/scenarios/<file>
  const char* mesh;      // overrides the scenario's mesh when non-null
  const char* motion;    // overrides the scenario's motion when non-null (JSON)
};

const ScenarioCase kScenarios[] = {
    {"cylinder_bend90", "cylinder_bend90.json", nullptr, nullptr},
    {"box_bend90", "box_bend90.json", nullptr, nullptr},
    {"cylinder_translate", "cylinder_bend90.json", nullptr, R"({"type":"translate","offset":[0,0.8,0.4]})"},
    {"cylinder_256x320", "cylinder_bend90.json", "builtin:cylinder?radius=1&height=4&segments=256&rings=320&cap_rings=0",
     nullptr},
};

std::shared_ptr<Problem> problem_for(const ScenarioCase& c) {
  static std::map<std::string, std::shared_ptr<Problem>> cache;
  auto& p = cache[c.name];
  if (!p) {
    const std::string path = source_tree(VFSD_SOURCE_DIR) + "/experiments/scenarios/" + c.file;
    Scenario s = load_scenario(path);
    if (c.motion) {
      // Re-parse with the motion replaced, so the scenario parser validates it.
      std::string json = scenario_to_json(s);
      const auto at = json.find("\"motion\"");
      const auto open = json.find('{', at);
      int depth = 0;
      size_t close = open;
      for (; close < json.size(); ++close) {
        if (json[close] == '{') ++depth;
        if (json[close] == '}' && --depth == 0) break;
      }
      json.replace(open, close - open + 1, c.motion);
      s = parse_scenario(json, path);
    }
    if (c.mesh) s.mesh = c.mesh;
    s.name = c.name;
    p = build_problem(s);
  }
  return p;
}

std::unique_ptr<Deformer> make_backend(const std::string& backend) {
  if (backend == "cpu") return std::make_unique<VfsdDeformer>(VfsdSettings{.compute_normals = false});
  gpu::GlslSettings s;
  s.precision = backend == "glsl_double" ? "double" : "float";
  s.compute_normals = false;
  return std::make_unique<gpu::GlslDeformer>(s);
}

void BM_VfsdDeform(benchmark::State& state, const ScenarioCase& sc, const std::string& backend) {
  std::shared_ptr<Problem> P;
  std::unique_ptr<Deformer> d;
  try {
    P = problem_for(sc);
    d = make_backend(backend);
    d->prepare(P);
    d->deform(1.0);  // warm-up: first-dispatch JIT, page faults
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  double gpu_ms = 0.0, upload_ms = 0.0, readback_ms = 0.0;
  for (auto _ : state) {
    DeformResult r = d->deform(1.0);
    benchmark::DoNotOptimize(r.positions.data());
    state.SetIterationTime(r.deform_ms * 1e-3);
    for (const auto& [k, v] : d->timing_split_ms()) {
      if (k == "dispatch_gpu") gpu_ms += v;
      if (k == "upload") upload_ms += v;
      if (k == "readback") readback_ms += v;
    }
  }
  const double n = static_cast<double>(state.iterations());
  const double support = P->regions.count(Region::Support);
  state.counters["#V"] = P->rest.num_vertices();
  state.counters["#F"] = P->rest.num_faces();
  state.counters["support"] = support;
  state.counters["support_vertices_per_s"] = benchmark::Counter(support * n, benchmark::Counter::kIsRate);
  state.counters["vertices_per_s"] =
      benchmark::Counter(static_cast<double>(P->rest.num_vertices()) * n, benchmark::Counter::kIsRate);
  if (backend != "cpu") {
    state.counters["dispatch_gpu_ms"] = gpu_ms / n;
    state.counters["upload_ms"] = upload_ms / n;
    state.counters["readback_ms"] = readback_ms / n;
    for (const auto& [k, v] : d->backend_info())
      if (k == "gl_renderer") state.SetLabel(v);
  } else {
    state.SetLabel("cpu threads=all");
  }
}

const bool kRegistered = [] {
  benchmark::AddCustomContext("build_type", VFSD_BUILD_TYPE);
  for (const auto& sc : kScenarios)
    for (const char* backend : {"cpu", "glsl_float", "glsl_double"})
      benchmark::RegisterBenchmark((std::string("BM_VfsdDeform/") + sc.name + "/" + backend).c_str(),
                                   [&sc, b = std::string(backend)](benchmark::State& st) { BM_VfsdDeform(st, sc, b); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
