// Cost of each metric on ~10k and ~100k-face meshes (the experiment runner's budget).
//   BM_<Metric>/<faces_k>   mesh: capped cylinder (R 1, height 4), bent by a smooth non-rigid map.
// Run: build/bin/vfsd_bench --benchmark_filter=Metrics --benchmark_format=json
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <map>

#include "mesh/builtin.h"
#include "metrics/field_distortion.h"
#include "metrics/metric_registry.h"
#include "metrics/self_intersections.h"
#include "metrics/surface_distortion.h"
#include "metrics/volume.h"

namespace {

struct Case {
  vfsd::Mesh rest;
  vfsd::Positions deformed;
};

/// ~10k faces: 64 segments × 70 rings (4 cap rings); ~100k faces: 200 × 240 (10 cap rings).
const Case& get_case(int faces_k) {
  static std::map<int, Case> cache;
  auto it = cache.find(faces_k);
  if (it != cache.end()) return it->second;
  vfsd::CylinderSettings s;
  if (faces_k <= 10) {
    s.segments = 64;
    s.rings = 70;
    s.cap_rings = 4;
  } else {
    s.segments = 200;
    s.rings = 240;
    s.cap_rings = 10;
  }
  Case c;
  c.rest = vfsd::make_cylinder(s);
  c.deformed = c.rest.V;
  for (Eigen::Index i = 0; i < c.rest.V.rows(); ++i) {  // twist + gentle bend
    const Eigen::Vector3d x = c.rest.V.row(i);
    const double a = 0.3 * x.z();
    c.deformed.row(i) << std::cos(a) * x.x() - std::sin(a) * x.y() + 0.05 * x.z() * x.z(),
        std::sin(a) * x.x() + std::cos(a) * x.y(), x.z();
  }
  return cache.emplace(faces_k, std::move(c)).first->second;
}

void counters(benchmark::State& st, const Case& c) {
  st.counters["V"] = c.rest.num_vertices();
  st.counters["F"] = c.rest.num_faces();
}

void BM_MetricsVolume(benchmark::State& st) {
  const Case& c = get_case(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(vfsd::evaluate_volume(c.rest, c.deformed));
  counters(st, c);
}

void BM_MetricsSelfIntersections(benchmark::State& st) {
  const Case& c = get_case(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(vfsd::evaluate_self_intersections(c.rest, c.deformed));
  counters(st, c);
}

void BM_MetricsSurfaceDistortion(benchmark::State& st) {
  const Case& c = get_case(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(vfsd::evaluate_surface_distortion(c.rest, c.deformed));
  counters(st, c);
}

void BM_MetricsLevelSetVolume(benchmark::State& st) {
  const Case& c = get_case(static_cast<int>(st.range(0)));
  const double h = vfsd::bounding_box_diagonal(c.rest.V) / 100.0;
  for (auto _ : st) benchmark::DoNotOptimize(vfsd::levelset_volume(c.deformed, c.rest.F, h));
  counters(st, c);
}

void BM_MetricsFieldHarmonic(benchmark::State& st) {
  const Case& c = get_case(static_cast<int>(st.range(0)));
  vfsd::FieldDistortionSettings s;
  s.levelset_volumes = false;
  long long voxels = 0;
  for (auto _ : st) {
    const auto d = vfsd::evaluate_field_distortion(c.rest, c.deformed, nullptr, s);
    voxels = d.voxels;
    benchmark::DoNotOptimize(d);
  }
  counters(st, c);
  st.counters["voxels"] = static_cast<double>(voxels);
}

void BM_MetricsFieldSpaceMap(benchmark::State& st) {
  const Case& c = get_case(static_cast<int>(st.range(0)));
  vfsd::FieldDistortionSettings s;
  s.levelset_volumes = false;
  const vfsd::SpaceMap phi = [](const Eigen::Vector3d& x) -> Eigen::Vector3d {
    const double a = 0.3 * x.z();
    return {std::cos(a) * x.x() - std::sin(a) * x.y() + 0.05 * x.z() * x.z(), std::sin(a) * x.x() + std::cos(a) * x.y(), x.z()};
  };
  for (auto _ : st) benchmark::DoNotOptimize(vfsd::evaluate_field_distortion(c.rest, c.deformed, &phi, s));
  counters(st, c);
}

void BM_MetricsFullReport(benchmark::State& st) {
  const Case& c = get_case(static_cast<int>(st.range(0)));
  vfsd::MetricInput in;
  in.rest = &c.rest;
  in.deformed = &c.deformed;
  auto names = vfsd::default_metric_names();
  names.push_back("field_distortion");  // the full report of `vfsd metrics`
  for (auto _ : st) benchmark::DoNotOptimize(vfsd::compute_metrics(names, in));
  counters(st, c);
}

#define VFSD_METRIC_BENCH(fn) BENCHMARK(fn)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond)->UseRealTime()
VFSD_METRIC_BENCH(BM_MetricsVolume);
VFSD_METRIC_BENCH(BM_MetricsSelfIntersections);
VFSD_METRIC_BENCH(BM_MetricsSurfaceDistortion);
VFSD_METRIC_BENCH(BM_MetricsLevelSetVolume);
VFSD_METRIC_BENCH(BM_MetricsFieldHarmonic);
VFSD_METRIC_BENCH(BM_MetricsFieldSpaceMap);
VFSD_METRIC_BENCH(BM_MetricsFullReport);

}  // namespace
