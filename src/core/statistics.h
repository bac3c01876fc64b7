#pragma once
/// \file statistics.h
/// The order statistics every module reports (timings, distortion percentiles, colour ranges), with
/// one definition each (docs/design.md "Statistics"):
/// - non-finite values (NaN, ±Inf) are dropped first: a failed repetition or an undefined per-element
///   figure never shifts a median or a percentile;
/// - percentile(q) interpolates linearly between the order statistics x_(0) ≤ … ≤ x_(n−1) at the
///   fractional rank q·(n − 1) (Hyndman–Fan type 7, numpy's and R's default); q is clamped to [0, 1];
/// - median = percentile(0.5): the middle value, or the mean of the two middle values;
/// - with no finite value left the result is empty (std::nullopt): the caller decides whether that is
///   a null figure or an error, so no NaN reaches a report.

#include <optional>
#include <vector>

namespace vfsd {

/// The q-quantile (type 7) of the finite values of `values`; empty when there are none.
std::optional<double> percentile(std::vector<double> values, double q);

/// percentile(values, 0.5).
std::optional<double> median(std::vector<double> values);

}  // namespace vfsd
