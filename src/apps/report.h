#pragma once
/// \file report.h
/// The deformation report of DESIGN.md ("Report (JSON) keys") as JSON.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

#include "deform/deformer.h"

namespace vfsd::app {

/// The report of one deformation; the metrics block is filled by add_metrics().
nlohmann::json make_report(const Problem& problem, const Deformer& deformer, double amount,
                           const DeformResult& result);

/// Which of the expensive metrics add_metrics computes.
struct MetricsSelection {
  /// OpenVDB field distortion (seconds on 10k-face meshes, so opt-in for single deformations).
  bool field_distortion = false;
  /// For VFSD methods, sample the flow of the field itself, with F from the variational equation,
  /// instead of the harmonic extension that every method gets. Caveat: the piecewise method defines the deformation on the surface only; inside the
  /// handle part of the volume the flow (b < 1 there) is not the rigid motion the handle vertices get,
  /// so the figures mix two maps. The default keeps the comparison uniform across methods.
  bool vfsd_space_map = false;
};

/// Fills report["metrics"] from the rest and deformed positions (volume always; the full metrics
/// when the metrics module is built in). The field distortion samples, with selection.vfsd_space_map
/// and a VFSD method in report["method"], the VFSD flow of `problem` at report["amount"]; otherwise
/// the harmonic extension of the vertex displacements (the same for every method).
void add_metrics(nlohmann::json& report, const Problem& problem, const Positions& deformed,
                 const MetricsSelection& selection = {});

/// The final check before a report is written (issue 9): nlohmann::json silently writes NaN and ±Inf as
/// null, so a non-finite number anywhere in `j` throws SolverFailure (exit 1) naming `what` and the key
/// path of the first one, e.g. "R.json: non-finite number (nan) at key 'metrics.volume_change_pct';
/// nothing written".
void require_finite_json(const nlohmann::json& j, const std::string& what);

/// A one-screen human summary of a report.
std::string summarize_report(const nlohmann::json& report);

}  // namespace vfsd::app
