// Issue 8: the CPU VFSD speed targets, measured with their own yardsticks in the same run:
//  - BM_FmaPeak: the machine's FMA peak in double and single precision (independent chains, 1 and 2 cores)
//    on every SIMD target this CPU runs (fma_peak.h; issue 21);
//  - BM_FieldKernel: the vectorised field kernel in GFLOP/s (analytic flop count) and as a fraction
//    of the peak measured in this process, in the precision its segment loop runs in, on every SIMD
//    target (BM_FieldKernelOneThread: the same on one thread by CPU time, for a loaded machine);
//  - BM_Bend50k: a 90° bend of a 50k-vertex box, normals included, after checking the accuracy target
//    (final positions within 1e-5 × bbox diagonal of RK4 with 1000 steps, on every support vertex);
//  - BM_Preflight: the tube-contact check every deform() runs first;
//  - BM_ScalingCylinder: vertices/s from 10k to 1M vertices with the peak resident memory.
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <time.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>
#include <sstream>

#include "deform/preflight.h"
#include "fma_peak.h"
#include "deform/reference_error.h"
#include "deform/vfsd_deformer.h"
#include "field/deformation_field.h"
#include "field/field_kernel.h"
#include "mesh/builtin.h"
#include "mesh/mesh.h"
#include "scenario/paper_cylinder.h"
#include "scenario/problem_builder.h"
#include "scenario/scenario.h"

namespace {

using namespace vfsd;

// The SIMD targets the benchmarks run besides the dispatched one (index 0): every Highway target of
// the field kernel this CPU runs, and the hand-written AVX-512 loop where the CPU has AVX-512.
const std::vector<std::string>& bench_targets() {
  static const std::vector<std::string> t = [] {
    std::vector<std::string> out{""};
    for (const std::string& n : field_kernel_simd_targets()) out.push_back(n);
#if defined(__x86_64__)
    __builtin_cpu_init();  // benchmarks register (and call this) during static initialisation
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"))
      out.emplace_back(kAvx512IntrinsicsTarget);
#endif
    return out;
  }();
  return t;
}

// The FMA loops' target for a kernel target: the hand-written loop is AVX-512 (Highway's avx3).
std::string fma_target_for(const std::string& kernel_target) {
  return kernel_target == kAvx512IntrinsicsTarget ? "avx3" : kernel_target;
}

// FMA chains (bench/fma_peak.h) on `threads` threads of the target.
double measure_peak_gflops(int threads, bool single, const std::string& target = {}) {
  const long iters = 2000000;
  const auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(0, threads, [&](int) {
    double s = 0;
    bench::fma_gflops_one_thread(iters, single, target, &s);
  });
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return bench::fma_flops_per_iteration(single, target) * iters * threads / s * 1e-9;
}

/// Best of three runs on both cores, measured once per process, per precision and target.
double peak_gflops(bool single, const std::string& target = {}) {
  static std::map<std::pair<bool, std::string>, double> peaks;
  const auto key = std::make_pair(single, bench::fma_target(target));
  const auto it = peaks.find(key);
  if (it != peaks.end()) return it->second;
  double best = 0;
  for (int rep = 0; rep < 3; ++rep) best = std::max(best, measure_peak_gflops(2, single, target));
  return peaks[key] = best;
}

// Arg(threads), Arg(0 = double, 1 = single precision), Arg(target: index into bench_targets(), 0 = the
// dispatched one).
void BM_FmaPeak(benchmark::State& state) {
  const std::string target = fma_target_for(bench_targets().at(state.range(2)));
  double g = 0;
  for (auto _ : state) g = measure_peak_gflops(static_cast<int>(state.range(0)), state.range(1) != 0, target);
  state.SetLabel(bench::fma_target(target));
  state.counters["GFLOPs"] = g;
}
void fma_peak_args(benchmark::internal::Benchmark* b) {
  for (int t = 0; t < static_cast<int>(bench_targets().size()); ++t) {
    if (bench_targets()[t] == kAvx512IntrinsicsTarget) continue;  // its peak is avx3's
    for (int single : {0, 1})
      for (int threads : {1, 2}) b->Args({threads, single, t});
  }
}
BENCHMARK(BM_FmaPeak)->ArgNames({"threads", "single", "target"})->Apply(fma_peak_args)
    ->Unit(benchmark::kMillisecond)->Iterations(3);

std::string rect_json(double z, int per_side) {
  std::ostringstream os;
  os.precision(17);
  const double c[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  os << "[";
  bool first = true;
  for (int k = 0; k < 4; ++k)
    for (int i = 0; i < per_side; ++i) {
      const double f = static_cast<double>(i) / per_side;
      os << (first ? "" : ",") << "[" << c[k][0] + (c[(k + 1) % 4][0] - c[k][0]) * f << ","
         << c[k][1] + (c[(k + 1) % 4][1] - c[k][1]) * f << "," << z << "]";
      first = false;
    }
  return os.str() + "]";
}

std::shared_ptr<Problem> cylinder(int segments, int rings, int points, double tolerance) {
  PaperCylinder c;  // scenario/paper_cylinder.h, bent 90° about x
  c.segments = segments;
  c.rings = rings;
  c.inner_points = ring_points(3.4, points);
  c.outer_points = ring_points(0.6, points);
  std::ostringstream integration;
  integration.precision(17);
  integration << R"({"method":"dopri5","tolerance":)" << tolerance << "}";
  c.integration = integration.str();
  return build_problem(parse_scenario(paper_cylinder_json(c), ""));
}

// The 50k box: 1×1×4, 40×40×292 divisions (49,922 vertices), 8-point rectangles at z = 1 and 3.
std::shared_ptr<Problem> box50k(double tolerance) {
  std::ostringstream os;
  os << R"({"name":"box50k","mesh":"builtin:box?size_x=1&size_y=1&size_z=4&nx=40&ny=40&nz=292",)"
     << R"("boundaries":{"inner":{"points":)" << rect_json(3.0, 2) << R"(,"threshold":0.03},"outer":{"points":)"
     << rect_json(1.0, 2) << R"(,"threshold":0.03}},"handle":{"knob":[0.5,0.5,4],"joint":[0.5,0.5,2]},)"
     << R"("motion":{"type":"rotate","axis":[1,0,0],"angle_deg":90},"integration":{"method":"dopri5","tolerance":)"
     << tolerance << "}}";
  return build_problem(parse_scenario(os.str(), ""));
}

// Analytic flops of one k = 2 kernel evaluation: 30 per segment, ≈150 for sincos, rotations, blend, v.
double kernel_flops(const Problem& P) {
  return 30.0 * (P.boundaries.inner.segments().size() + P.boundaries.outer.segments().size()) + 150.0;
}

// The rest positions of the support vertices packed kLanes at a time (whole batches only, at most
// max_batches of them).
std::vector<LanePoints> support_lane_points(const Problem& P, int max_batches) {
  const auto support = P.regions.vertices(Region::Support);
  const int batches = std::min(max_batches, static_cast<int>(support.size()) / kLanes);
  std::vector<LanePoints> points(batches);
  for (int b = 0; b < batches; ++b)
    for (int l = 0; l < kLanes; ++l) {
      const int v = support[b * kLanes + l];
      points[b].x[l] = P.rest.V(v, 0), points[b].y[l] = P.rest.V(v, 1), points[b].z[l] = P.rest.V(v, 2);
    }
  return points;
}

// Whether the kernel's segment loop runs in single precision (the peak to compare with).
bool runs_single(const FieldKernel& kernel) {
  return kernel.code() == KernelCode::Avx512Single || kernel.code() == KernelCode::SimdSingle;
}

// Arg(boundary points), Arg(KernelPath: 0 = Fastest (single-precision segment sums), 1 = Double),
// Arg(target: index into bench_targets(), 0 = the dispatched one).
// Each iteration evaluates every support vertex at 8 times in one parallel_for, so the fork/join of the
// thread pool (about 5 µs) is not part of the kernel's time.
void BM_FieldKernel(benchmark::State& state) {
  const auto P = cylinder(64, 80, static_cast<int>(state.range(0)), 1e-7);
  const DeformationField f(P->boundaries.inner, P->boundaries.outer, P->boundaries.params, P->motion,
                           MotionField::from_motion(P->motion));
  const std::string target = bench_targets().at(state.range(2));
  const FieldKernel kernel(f, state.range(1) == 0 ? KernelPath::Fastest : KernelPath::Double, target);
  const std::vector<LanePoints> points = support_lane_points(*P, std::numeric_limits<int>::max());
  const int batches = static_cast<int>(points.size());
  constexpr int kTimes = 8;
  double seconds = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<int>(0, batches, 16), [&](const tbb::blocked_range<int>& r) {
      LaneArray t;
      LanePoints v;
      for (int i = 0; i < kTimes; ++i) {
        for (int l = 0; l < kLanes; ++l) t[l] = (i + 0.5) / kTimes;
        for (int b = r.begin(); b != r.end(); ++b) {
          kernel.velocity(points[b], t, v);
          benchmark::DoNotOptimize(v);
        }
      }
    });
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const bool single = runs_single(kernel);
  const double evals = static_cast<double>(batches) * kLanes * kTimes * state.iterations();
  const double gflops = evals * kernel_flops(*P) * 1e-9;
  const std::string peak_target = fma_target_for(target);
  state.SetLabel(kernel.code_name() + " (peak: " + bench::fma_target(peak_target) + ")");
  state.counters["evals/s"] = benchmark::Counter(evals, benchmark::Counter::kIsRate);
  state.counters["GFLOPs"] = benchmark::Counter(gflops, benchmark::Counter::kIsRate);
  // The fraction of the peak of the precision the segment loop runs in (the conservative yardstick).
  // The peak of the same target, measured in this process.
  state.counters["peak_GFLOPs"] = peak_gflops(single, peak_target);
  state.counters["frac_of_peak"] = gflops / seconds / peak_gflops(single, peak_target);
}
// The dispatched target at every size; every other target at 23 points (the Table 1 cylinder stand-in).
void field_kernel_args(benchmark::internal::Benchmark* b) {
  for (int points : {8, 17, 23, 32})
    for (int dbl : {0, 1}) b->Args({points, dbl, 0});
  for (int t = 1; t < static_cast<int>(bench_targets().size()); ++t)
    for (int dbl : {0, 1}) b->Args({23, dbl, t});
}
BENCHMARK(BM_FieldKernel)->ArgNames({"points", "double", "target"})->Apply(field_kernel_args)
    ->Unit(benchmark::kMicrosecond)->UseRealTime();

// The same on one thread, timed by the thread's CPU time, against the one-thread FMA peak timed the
// same way (both measured in this process, per target): on a shared, loaded machine the wall-clock rates
// above move with the load, these much less. Arg(points), Arg(double), Arg(target) as above.
double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double peak_gflops_one_thread_cpu(bool single, const std::string& target) {
  static std::map<std::pair<bool, std::string>, double> peaks;
  const auto key = std::make_pair(single, bench::fma_target(target));
  const auto it = peaks.find(key);
  if (it != peaks.end()) return it->second;
  const long iters = 2000000;
  double best = 0;
  for (int rep = 0; rep < 5; ++rep) {
    double wall = 0, cpu = 0;
    bench::fma_gflops_one_thread(iters, single, target, &wall, &cpu);
    best = std::max(best, bench::fma_flops_per_iteration(single, target) * iters / cpu * 1e-9);
  }
  return peaks[key] = best;
}

void BM_FieldKernelOneThread(benchmark::State& state) {
  const auto P = cylinder(64, 80, static_cast<int>(state.range(0)), 1e-7);
  const DeformationField f(P->boundaries.inner, P->boundaries.outer, P->boundaries.params, P->motion,
                           MotionField::from_motion(P->motion));
  const std::string target = bench_targets().at(state.range(2));
  const FieldKernel kernel(f, state.range(1) == 0 ? KernelPath::Fastest : KernelPath::Double, target);
  const std::vector<LanePoints> points = support_lane_points(*P, 256);
  const int batches = static_cast<int>(points.size());
  LaneArray t;
  LanePoints v;
  for (int l = 0; l < kLanes; ++l) t[l] = 0.5;
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = thread_cpu_seconds();
    for (int b = 0; b < batches; ++b) {
      kernel.velocity(points[b], t, v);
      benchmark::DoNotOptimize(v);
    }
    cpu += thread_cpu_seconds() - c0;
  }
  const bool single = runs_single(kernel);
  const double evals = static_cast<double>(batches) * kLanes * state.iterations();
  const std::string peak_target = fma_target_for(target);
  const double peak = peak_gflops_one_thread_cpu(single, peak_target);
  state.SetLabel(kernel.code_name() + " (peak: " + bench::fma_target(peak_target) + ")");
  state.counters["evals_per_cpu_s"] = evals / cpu;
  state.counters["peak_GFLOPs_cpu"] = peak;
  state.counters["frac_of_peak_cpu"] = evals * kernel_flops(*P) * 1e-9 / cpu / peak;
}
void field_kernel_one_thread_args(benchmark::internal::Benchmark* b) {
  for (int t = 0; t < static_cast<int>(bench_targets().size()); ++t)
    for (int dbl : {0, 1}) b->Args({23, dbl, t});
}
BENCHMARK(BM_FieldKernelOneThread)->ArgNames({"points", "double", "target"})->Apply(field_kernel_one_thread_args)
    ->Unit(benchmark::kMicrosecond);

// Accuracy gate: every support vertex against its RK4 path line (vfsd_reference_error's defaults).
bool accurate(const Problem& P, const DeformResult& r, double* worst_out) {
  *worst_out = vfsd_reference_error(P, 1.0, r.positions).max_relative;
  return *worst_out <= 1e-5;
}

void BM_Bend50k(benchmark::State& state) {
  const auto P = box50k(3e-8);  // the Table 1 tolerance
  VfsdDeformer d;
  d.prepare(P);
  double worst = 0;
  if (!accurate(*P, d.deform(1.0), &worst)) {
    state.SkipWithError("accuracy target missed: error above 1e-5 x bbox diagonal");
    return;
  }
  double ms = 0;
  for (auto _ : state) {
    const DeformResult r = d.deform(1.0);
    ms = r.deform_ms + r.normals_ms;
    benchmark::DoNotOptimize(r.positions.data());
  }
  state.counters["vertices"] = P->rest.num_vertices();
  state.counters["support"] = P->regions.count(Region::Support);
  state.counters["v/s"] = benchmark::Counter(static_cast<double>(P->rest.num_vertices()) * state.iterations(),
                                             benchmark::Counter::kIsRate);
  state.counters["rel_err_vs_rk4"] = worst;
  state.counters["last_ms_incl_normals"] = ms;
}
BENCHMARK(BM_Bend50k)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The tube-contact pre-flight that every deform() runs before integrating (Arg: boundary points per
// polygon; the 90° bend of the Table 1 stand-ins). On the 14-point finger stand-in it took 0.24 ms, a
// fifth of the deformation, before the bounding-sphere pruning of preflight.cpp.
void BM_Preflight(benchmark::State& state) {
  const auto P = cylinder(64, 80, static_cast<int>(state.range(0)), 1e-7);
  const Boundaries& b = P->boundaries;
  const TubeRadii radii = tube_radii(b.inner, b.params.t_inner, b.outer, b.params.t_outer);
  PreflightReport rep;
  for (auto _ : state) {
    rep = preflight_tubes(b.inner, b.outer, radii, P->motion);
    benchmark::DoNotOptimize(rep.min_gap);
  }
  state.counters["time_samples"] = rep.time_samples;
}
BENCHMARK(BM_Preflight)->ArgName("points")->Arg(8)->Arg(14)->Arg(23)->Unit(benchmark::kMicrosecond);

// Area-weighted vertex normals of the 1M-vertex cylinder of the scaling row (the last step of every VFSD
// frame), Arg: threads (parts over vertex ranges, bit-identical for any count, mesh/normals_plan.cpp).
void BM_VertexNormals(benchmark::State& state) {
  static const Mesh m = make_cylinder({.radius = 1, .height = 4, .segments = 1024, .rings = 652, .cap_rings = 162});
  const int threads = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(vertex_normals(m.V, m.F, threads).data());
  state.counters["vertices"] = static_cast<double>(m.V.rows());
}
BENCHMARK(BM_VertexNormals)->ArgName("threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ScalingCylinder(benchmark::State& state) {
  const int segments = static_cast<int>(state.range(0));
  const auto P = cylinder(segments, segments * 5 / 4, 8, 1e-7);
  VfsdDeformer d;
  d.prepare(P);
  for (auto _ : state) benchmark::DoNotOptimize(d.deform(1.0).positions.data());
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  state.counters["vertices"] = P->rest.num_vertices();
  state.counters["v/s"] = benchmark::Counter(static_cast<double>(P->rest.num_vertices()) * state.iterations(),
                                             benchmark::Counter::kIsRate);
  state.counters["peak_rss_MiB"] = ru.ru_maxrss / 1024.0;
}
// ≈10k, 40k, 160k, 1M vertices.
BENCHMARK(BM_ScalingCylinder)->Arg(80)->Arg(160)->Arg(320)->Arg(800)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
