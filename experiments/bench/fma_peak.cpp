// FMA-peak loops over Google Highway (fma_peak.h); foreach_target.h includes this file once per target.
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS HWY_SSSE3  // as src/field/segment_lanes_simd.cpp
#endif

#include "fma_peak.h"

#include <chrono>
#include <cstddef>
#include <cstdint>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "fma_peak.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace vfsd::bench {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// 12 independent chains: at 4 cycles of FMA latency and 2 FMA pipes 8 keep the pipes busy, and 12
// accumulators plus the two constants fit the 16 vector registers of AVX2/SSE4 (the 16 chains of
// 16 lanes that the loop had before issue 21 spilled there, so its AVX2 "peak" was a third too low).
template <class T>
HWY_NOINLINE T chains(long iterations) {
  const hn::ScalableTag<T> d;
  using V = hn::Vec<decltype(d)>;
  const V a = hn::Set(d, T(0.999999)), b = hn::Set(d, T(1e-7)), step = hn::Set(d, T(1e-3));
  V c0 = hn::Set(d, T(1)), c1 = hn::Add(c0, step), c2 = hn::Add(c1, step), c3 = hn::Add(c2, step);
  V c4 = hn::Add(c3, step), c5 = hn::Add(c4, step), c6 = hn::Add(c5, step), c7 = hn::Add(c6, step);
  V c8 = hn::Add(c7, step), c9 = hn::Add(c8, step), c10 = hn::Add(c9, step), c11 = hn::Add(c10, step);
  for (long i = 0; i < iterations; ++i) {
    c0 = hn::MulAdd(c0, a, b), c1 = hn::MulAdd(c1, a, b), c2 = hn::MulAdd(c2, a, b), c3 = hn::MulAdd(c3, a, b);
    c4 = hn::MulAdd(c4, a, b), c5 = hn::MulAdd(c5, a, b), c6 = hn::MulAdd(c6, a, b), c7 = hn::MulAdd(c7, a, b);
    c8 = hn::MulAdd(c8, a, b), c9 = hn::MulAdd(c9, a, b), c10 = hn::MulAdd(c10, a, b), c11 = hn::MulAdd(c11, a, b);
  }
  const V s = hn::Add(hn::Add(hn::Add(hn::Add(c0, c1), hn::Add(c2, c3)), hn::Add(hn::Add(c4, c5), hn::Add(c6, c7))),
                      hn::Add(hn::Add(c8, c9), hn::Add(c10, c11)));
  return hn::GetLane(hn::SumOfLanes(d, s));
}

double run(long iterations, bool single) {
  return single ? static_cast<double>(chains<float>(iterations)) : chains<double>(iterations);
}

double flops(bool single) {
  return 24.0 * static_cast<double>(single ? hn::Lanes(hn::ScalableTag<float>()) : hn::Lanes(hn::ScalableTag<double>()));
}

detail::FmaEntry entry() { return {HWY_TARGET, &run, &flops}; }

}  // namespace HWY_NAMESPACE
}  // namespace vfsd::bench
HWY_AFTER_NAMESPACE();

#if HWY_ONCE

#include <benchmark/benchmark.h>
#include <time.h>

#include <vector>

#include "field/simd_target.h"

namespace vfsd::bench {

namespace {

// One entry per compiled target, as in src/field/segment_lanes_simd.cpp.
using Entry = detail::FmaEntry;

Entry pick(std::string_view target) {
  static const std::vector<Entry> all = [] {
    using Fn = Entry (*)();
    const Fn fns[] = {HWY_CHOOSE_TARGET_LIST(entry), HWY_CHOOSE_FALLBACK(entry)};
    std::vector<Entry> out;
    for (Fn f : fns)
      if (f != nullptr) out.push_back(f());
    return out;
  }();
  std::vector<int64_t> bits;
  for (const Entry& e : all) bits.push_back(e.target);
  const int64_t bit = simd_pick(bits, target);
  for (const Entry& e : all)
    if (e.target == bit) return e;
  return all.back();
}

}  // namespace

std::string fma_target(std::string_view target) { return simd_target_name(pick(target).target); }

double fma_gflops_one_thread(long iterations, bool single, std::string_view target, double* seconds,
                             double* cpu_seconds) {
  const Entry e = pick(target);
  const auto thread_cpu = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  const double c0 = thread_cpu();
  const auto t0 = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(e.run(iterations, single));
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (cpu_seconds) *cpu_seconds = thread_cpu() - c0;
  return e.flops(single) * static_cast<double>(iterations) / *seconds * 1e-9;
}

double fma_flops_per_iteration(bool single, std::string_view target) { return pick(target).flops(single); }

}  // namespace vfsd::bench

#endif  // HWY_ONCE
