#pragma once
// The FMA peak of the SIMD target the field kernel dispatches to (issue 21): the yardstick of
// BM_FieldKernel's frac_of_peak. One source over Google Highway, compiled for every target
// (fma_peak.cpp), chosen at run time as the kernel's segment loop is (src/field/simd_target.h).
#include <cstdint>
#include <string>
#include <string_view>

namespace vfsd::bench {

namespace detail {
/// One target's loops (fma_peak.cpp).
struct FmaEntry {
  int64_t target;
  double (*run)(long iterations, bool single);
  double (*flops)(bool single);
};
}  // namespace detail

/// Lower-case name of the target fma_gflops runs for `target` (empty: the dispatched one).
std::string fma_target(std::string_view target = {});

/// FLOP/s ÷ 1e9 of 12 independent chains of vector FMAs on one thread for `iterations` iterations, in
/// single or double precision, on `target` (empty: the best this CPU runs under VFSD_SIMD_TARGET).
/// `seconds` receives the wall time taken, `cpu_seconds` (if not null) the calling thread's CPU time, and
/// the result is flops ÷ wall time.
double fma_gflops_one_thread(long iterations, bool single, std::string_view target, double* seconds,
                             double* cpu_seconds = nullptr);

/// Flops per iteration of fma_gflops_one_thread (12 chains × lanes × 2).
double fma_flops_per_iteration(bool single, std::string_view target = {});

}  // namespace vfsd::bench
