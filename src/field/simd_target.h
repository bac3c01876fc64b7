#pragma once
/// \file simd_target.h
/// Run-time choice of the SIMD target (Google Highway) for the field kernel's segment loop and the
/// FMA-peak benchmark (issue 21; docs/method.md "CPU kernel"). Highway compiles each of those
/// translation units once per target (AVX-512 = Highway's "avx3", AVX2, SSE4, EMU128 on x86-64; NEON,
/// SVE, SVE2 on AArch64) and the best one the CPU runs is called. The environment variable
/// VFSD_SIMD_TARGET caps the choice, to emulate a smaller CPU: VFSD_SIMD_TARGET=avx2 on an AVX-512 machine
/// runs the AVX2 code (and what lies below it when the CPU lacks AVX2).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vfsd {

/// Highway's bit of a target name, case-insensitive: Highway's names ("avx3", "avx3_dl", "avx2", "sse4",
/// "ssse3", "emu128", "scalar", "neon", "sve", "sve2", ...) and "avx512" for "avx3". 0 when unknown.
int64_t simd_target_bit(std::string_view name);

/// Lower-case Highway name of one target bit ("avx3", "avx2", ...; "?" for none).
std::string simd_target_name(int64_t bit);

/// The environment's cap: the bit VFSD_SIMD_TARGET names, 0 when the variable is unset or empty.
/// \throw InvalidInput naming the value and the known names when it names no target.
int64_t simd_target_cap();

/// The targets this CPU runs (Highway's SupportedTargets()) that are not better than the cap.
int64_t simd_allowed_targets();

/// Among `compiled` (target bits, any order): the one named `name` when it is not empty (it must be
/// compiled and run on this CPU; the cap does not apply), else the best allowed one (lower bits are
/// better in Highway).
/// \throw InvalidInput when the named target is not compiled or not supported, or none is allowed.
int64_t simd_pick(const std::vector<int64_t>& compiled, std::string_view name = {});

/// Names of the `compiled` targets this CPU runs, best first, ignoring the cap (for tests and benchmarks).
std::vector<std::string> simd_supported_names(const std::vector<int64_t>& compiled);

}  // namespace vfsd
