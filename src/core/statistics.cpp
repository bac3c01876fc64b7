#include "core/statistics.h"

#include <algorithm>
#include <cmath>

namespace vfsd {

std::optional<double> percentile(std::vector<double> values, double q) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double x) { return !std::isfinite(x); }),
               values.end());
  if (values.empty()) return std::nullopt;
  q = std::isfinite(q) ? std::clamp(q, 0.0, 1.0) : 0.5;
  const double rank = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  // Two selections instead of a full sort: x_(lo), then the smallest of what lies above it.
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(lo), values.end());
  const double x_lo = values[lo];
  if (hi == lo) return x_lo;
  const double x_hi = *std::min_element(values.begin() + static_cast<std::ptrdiff_t>(hi), values.end());
  return x_lo + (rank - static_cast<double>(lo)) * (x_hi - x_lo);
}

std::optional<double> median(std::vector<double> values) { return percentile(std::move(values), 0.5); }

}  // namespace vfsd
