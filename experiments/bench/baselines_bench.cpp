// Setup and per-frame cost of vfsd (CPU) and every surface solve of the method registry on the builtin cylinder
// bend at about 10k, 50k and 100k vertices (docs/design.md "Code conventions" R11: phases timed separately).
//   BM_Setup/<method>/<size>: Deformer::prepare (factorisation, CGAL preprocess; vfsd: region lists)
//   BM_Frame/<method>/<size>: Deformer::deform(1) after one prepare (basis product, back-substitution,
//                             ARAP iterations, VFSD path lines), normals included; counter solve_ms is
//                             the method's own deform_ms without normals.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>
#include <sstream>

#include "methods/method_registry.h"
#include "scenario/paper_cylinder.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace {

using namespace vfsd;

// (segments, rings) giving about 10k, 50k and 100k vertices with square-ish side cells.
constexpr int kSizes[3][2] = {{104, 66}, {232, 148}, {328, 209}};

std::shared_ptr<const Problem> cylinder(int size) {
  static std::map<int, std::shared_ptr<const Problem>> cache;
  auto& p = cache[size];
  if (!p) {
    PaperCylinder c;  // scenario/paper_cylinder.h: octagons at z 3.4 and 0.6, t 0.1, bent 90° about x
    c.segments = kSizes[size][0];
    c.rings = kSizes[size][1];
    p = build_problem(parse_scenario(paper_cylinder_json(c), ""));
  }
  return p;
}

// Default options: vfsd on the CPU with all threads, as every earlier run of this suite measured it.
std::unique_ptr<Deformer> make(const std::string& method) { return make_deformer(method, {}); }

void counters(benchmark::State& state, const Problem& p) {
  state.counters["V"] = p.rest.num_vertices();
  state.counters["F"] = p.rest.num_faces();
  state.counters["support"] = p.regions.count(Region::Support);
}

void BM_Setup(benchmark::State& state, std::string method, int size) {
  const auto problem = cylinder(size);
  for (auto _ : state) {
    auto d = make(method);
    d->prepare(problem);
    benchmark::DoNotOptimize(d.get());
  }
  counters(state, *problem);
}

void BM_Frame(benchmark::State& state, std::string method, int size) {
  const auto problem = cylinder(size);
  auto d = make(method);
  d->prepare(problem);
  double solve_ms = 0.0;
  for (auto _ : state) {
    DeformResult r = d->deform(1.0);
    solve_ms += r.deform_ms;
    benchmark::DoNotOptimize(r.positions.data());
  }
  counters(state, *problem);
  state.counters["solve_ms"] = benchmark::Counter(solve_ms, benchmark::Counter::kAvgIterations);
  state.counters["setup_ms"] = d->setup_ms();
}

const int registered = [] {
  std::vector<std::string> methods = {"vfsd"};
  for (const MethodInfo& m : method_registry())
    if (m.kind == MethodKind::SurfaceSolve && m.available) methods.push_back(m.name);
  const char* labels[3] = {"10k", "50k", "100k"};
  for (int size = 0; size < 3; ++size)
    for (const auto& m : methods) {
      benchmark::RegisterBenchmark(("BM_Setup/" + m + "/" + labels[size]).c_str(), BM_Setup, m, size)
          ->Unit(benchmark::kMillisecond);
      benchmark::RegisterBenchmark(("BM_Frame/" + m + "/" + labels[size]).c_str(), BM_Frame, m, size)
          ->Unit(benchmark::kMillisecond);
    }
  return 0;
}();

}  // namespace
