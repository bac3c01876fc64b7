#pragma once
/// \file reports.h
/// Post-processing of an experiment folder: reads the complete cell records of DIR/cells/ and writes
/// Markdown tables atomically: DIR/summary.md (always), DIR/table1.md (the paper's Table 1 next to
/// ours), DIR/scaling.md (time versus vertex count with fitted exponents).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sweep/experiment_spec.h"

namespace vfsd::sweep {

/// The complete records of the experiment's cells found in `dir`, in cell order.
std::vector<nlohmann::json> load_records(const ExperimentSpec& spec, const std::filesystem::path& dir);

/// "CPU model, N logical cores" from /proc/cpuinfo, the build type and whether malloc uses huge pages.
std::string describe_machine();

/// summary.md: per scenario × method, over the amounts: worst |volume change|, most new
/// self-intersections, worst distortion (conformal p95), setup ms and deform ms (median of the cells'
/// medians), cells ok/failed. `total_cells` > records marks the table as partial.
std::string summary_markdown(const ExperimentSpec& spec, const std::vector<nlohmann::json>& records, int total_cells);

/// table1.md: per scenario entry and VFSD backend, vertices/s for integration and integration +
/// normals (median over repetitions, with the range), next to the entry's "paper" figures.
std::string table1_markdown(const ExperimentSpec& spec, const std::vector<nlohmann::json>& records);

/// scaling.md: per method, setup and per-frame time versus vertices, and the least-squares exponent
/// p of t ≈ c·V^p on log-log axes.
std::string scaling_markdown(const ExperimentSpec& spec, const std::vector<nlohmann::json>& records);

/// The smallest ratio of the largest to the smallest size that fit_exponent fits over.
constexpr double kMinFitSpan = 2.0;

/// Least-squares slope of log(y) against log(x) over the pairs with x, y > 0 (NaN for < 2 pairs, or when
/// those pairs' x span less than a factor kMinFitSpan).
double fit_exponent(const std::vector<double>& x, const std::vector<double>& y);

/// Writes summary.md and every report the spec asks for; returns the paths written.
std::vector<std::filesystem::path> write_reports(const ExperimentSpec& spec, const std::filesystem::path& dir,
                                                 int total_cells);

}  // namespace vfsd::sweep
