#include "field/simd_target.h"

#include <hwy/targets.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include "core/errors.h"

namespace vfsd {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// Every target bit Highway 1.0 names (64 bits; unnamed ones print "Unknown").
std::vector<int64_t> all_bits() {
  std::vector<int64_t> bits;
  for (int b = 0; b < 63; ++b) {
    const int64_t bit = int64_t{1} << b;
    if (std::string_view(hwy::TargetName(bit)) != "Unknown") bits.push_back(bit);
  }
  return bits;
}

}  // namespace

int64_t simd_target_bit(std::string_view name) {
  const std::string n = lower(name);
  if (n == "avx512") return HWY_AVX3;
  for (int64_t bit : all_bits())
    if (lower(hwy::TargetName(bit)) == n) return bit;
  return 0;
}

std::string simd_target_name(int64_t bit) {
  if (bit == 0 || (bit & (bit - 1)) != 0) return "?";
  return lower(hwy::TargetName(bit));
}

int64_t simd_target_cap() {
  const char* env = std::getenv("VFSD_SIMD_TARGET");
  if (!env || !*env) return 0;
  const int64_t bit = simd_target_bit(env);
  if (bit == 0) {
    std::string known;
    for (int64_t b : all_bits()) known += (known.empty() ? "" : ", ") + simd_target_name(b);
    VFSD_THROW(InvalidInput, "VFSD_SIMD_TARGET='", env, "' names no SIMD target (known: avx512, ", known, ")");
  }
  return bit;
}

int64_t simd_allowed_targets() {
  const int64_t cap = simd_target_cap();
  const int64_t supported = hwy::SupportedTargets();
  // Lower bits are better targets: keep the cap and everything above it.
  return cap == 0 ? supported : supported & ~(cap - 1);
}

int64_t simd_pick(const std::vector<int64_t>& compiled, std::string_view name) {
  if (!name.empty()) {
    const int64_t bit = simd_target_bit(name);
    const bool built = std::find(compiled.begin(), compiled.end(), bit) != compiled.end();
    VFSD_CHECK(bit != 0 && built && (hwy::SupportedTargets() & bit) != 0, "SIMD target '", name,
               "' is not compiled or not supported by this CPU");
    return bit;
  }
  const int64_t allowed = simd_allowed_targets();
  int64_t best = 0;
  for (int64_t bit : compiled)
    if ((allowed & bit) != 0 && (best == 0 || bit < best)) best = bit;
  VFSD_CHECK(best != 0, "no compiled SIMD target runs here under VFSD_SIMD_TARGET='",
             std::getenv("VFSD_SIMD_TARGET") ? std::getenv("VFSD_SIMD_TARGET") : "", "'");
  return best;
}

std::vector<std::string> simd_supported_names(const std::vector<int64_t>& compiled) {
  std::vector<int64_t> bits;
  for (int64_t bit : compiled)
    if ((hwy::SupportedTargets() & bit) != 0) bits.push_back(bit);
  std::sort(bits.begin(), bits.end());
  std::vector<std::string> names;
  for (int64_t bit : bits) names.push_back(simd_target_name(bit));
  return names;
}

}  // namespace vfsd
