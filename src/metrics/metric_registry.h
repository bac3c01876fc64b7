#pragma once
/// \file metric_registry.h
/// The metrics of this build, in one table (metric_registry.cpp), and the one way to compute a
/// selection of them into a report's `metrics` block. The `vfsd` commands, the experiment runner, its
/// CSV and its reports all iterate this table (docs/extending.md "Adding a metric").

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "metrics/metric.h"

namespace vfsd {

/// Every metric, in the order of the CSV columns and the summary.
const std::vector<Metric>& metric_registry();

/// The metric called `name`, or nullptr.
const Metric* find_metric(const std::string& name);

/// The names of metric_registry(), in order.
std::vector<std::string> metric_names();

/// The metrics with Metric::default_on, in order.
std::vector<std::string> default_metric_names();

/// \throw InvalidInput "WHAT: unknown metric 'x' (valid: ...)" for a name not in the registry.
void require_known_metrics(const std::vector<std::string>& names, const std::string& what);

/// The metrics block of a report: every selected metric (and every Metric::always_on one) computes its
/// keys; every other metric of
/// the registry writes its keys as null with its null-reason key "not requested", so a block always
/// has the same keys. `timing_ms` holds the milliseconds of each computed metric and their total.
/// \throw InvalidInput for an unknown name, an empty or invalid rest mesh, a vertex count mismatch, a
///        non-finite deformed position (names the vertex), regions of another size or invalid options.
nlohmann::json compute_metrics(const std::vector<std::string>& names, const MetricInput& input,
                               const MetricOptions& options = {});

/// The human summary of a metrics block: the summary lines of the registry's metrics, in order.
std::string summarize_metrics(const nlohmann::json& block);

/// Every column of every metric, in registry order (what cells.csv prints, for experiments and compare).
std::vector<MetricColumn> metric_columns();

}  // namespace vfsd
