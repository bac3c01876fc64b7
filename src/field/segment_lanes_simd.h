#pragma once
/// \file segment_lanes_simd.h
/// The k = 2 polygon-distance loop of the field kernel (PairDistanceFn, segment_lanes.h) written once
/// over Google Highway and compiled for every SIMD target of the architecture (issue 21): AVX-512
/// ("avx3"), AVX2, SSE4 and EMU128 (portable C++, the fallback) on x86-64; NEON, SVE and SVE2 on
/// AArch64. Float and double lanes, the same operations as the hand-written AVX-512 loop
/// (segment_lanes_avx512.h), so every target keeps its error control. Internal to the field kernel.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "field/segment_lanes.h"

namespace vfsd::detail {

/// One target's compiled loops.
struct SimdSegmentLoop {
  int64_t target = 0;  ///< Highway's target bit (simd_target.h)
  PairDistanceFn<float> single = nullptr;
  PairDistanceFn<double> dbl = nullptr;
};

/// Every target compiled into this build (whether or not this CPU runs it), best first.
const std::vector<SimdSegmentLoop>& simd_segment_loops();

/// The loops of the target `name` (empty: the best this CPU runs under VFSD_SIMD_TARGET; see
/// simd_pick in simd_target.h, which throws InvalidInput for names that do not run here).
SimdSegmentLoop simd_segment_loop(std::string_view name = {});

}  // namespace vfsd::detail
