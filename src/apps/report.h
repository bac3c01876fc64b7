#pragma once
/// \file report.h
/// The deformation report of DESIGN.md ("Report (JSON) keys") as JSON.

#include <nlohmann/json.hpp>
#include <string>

#include "deform/deformer.h"

namespace vfsd::app {

/// The report of one deformation; the metrics block is filled by add_metrics().
nlohmann::json make_report(const Problem& problem, const Deformer& deformer, double amount,
                           const DeformResult& result);

/// Fills report["metrics"] from the rest and deformed positions (volume always; the full metrics
/// when the metrics module is built in).
void add_metrics(nlohmann::json& report, const Problem& problem, const Positions& deformed);

/// A one-screen human summary of a report.
std::string summarize_report(const nlohmann::json& report);

}  // namespace vfsd::app
