#pragma once
/// \file deformation_report.h
/// The report of one deformation (docs/design.md "Report (JSON) keys"), the one failure policy every
/// command applies, and the check that keeps non-finite numbers out of every file. `vfsd deform`,
/// `vfsd compare` and the experiment runner all build their reports here, so a result that fails one
/// of them fails all of them for the same reason, in the same words.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "deform/deformer.h"
#include "metrics/metric.h"

namespace vfsd {

/// The report without its metrics block: scenario, method, backend, amount, sizes, region counts,
/// timing_ms (setup, deform, normals, total, split_*), backend_info, integration statistics and, for a
/// refining method, "refinement" (docs/design.md). A deformer with a result_problem() (vfsd-refined) is
/// reported on that problem (its refined mesh) instead of `problem`; so is measured_report().
nlohmann::json deformation_report(const Problem& problem, const Deformer& deformer, double amount,
                                  const DeformResult& result);

/// deformation_report() plus the metrics block of `metrics` (metric_registry.h names), computed with
/// the problem's regions and, for a space deformation (method_registry.h), its flow. `positions_at`
/// deforms the same method at other amounts (the static_contact metric samples the motion with it).
nlohmann::json measured_report(const Problem& problem, const Deformer& deformer, double amount,
                               const DeformResult& result, const std::vector<std::string>& metrics,
                               const MetricOptions& options = {}, const PositionsAt& positions_at = {});

/// Why a result of `method` must not be used, or "" when it may (docs/design.md "Failure policy"): a
/// non-finite position (require_finite_result's message, naming the vertex), or support vertices that ended inside a tube (band violations: the
/// tubes nearly touch, so the piecewise deformation is not the flow there). A failed result is
/// recorded as failed by experiments and compare and writes nothing in `vfsd deform` (exit 1).
std::string result_failure(const DeformResult& result, const std::string& method);

/// nlohmann::json silently writes NaN and ±Inf as null, so a non-finite number anywhere in `j` throws
/// SolverFailure (exit 1) naming `what` and the key path of the first one, e.g. "R.json: non-finite
/// number (nan) at key 'metrics.volume_change_pct'; nothing written".
void require_finite_json(const nlohmann::json& j, const std::string& what);

/// The report's "refinement" block of a RefineReport (docs/design.md "Report (JSON) keys").
nlohmann::json refinement_json(const RefineReport& report);

/// A one-screen human summary of a report (the metric lines come from the metric registry).
std::string summarize_report(const nlohmann::json& report);

}  // namespace vfsd
