#pragma once
/// \file metric.h
/// What a metric is (docs/extending.md "Adding a metric"): a name, the options it reads, a computation
/// that writes its keys into a report's `metrics` block, the CSV columns experiments and `vfsd compare`
/// print for it, and its line of the human summary. Every metric is one file that returns a Metric
/// (e.g. volume_metric.cpp); metric_registry.cpp lists them, and every command, the experiment runner
/// and the reports iterate that list, so nothing else names a metric's keys.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "deform/problem.h"
#include "deform/regions.h"
#include "mesh/mesh.h"
#include "metrics/field_distortion.h"
#include "metrics/fold_attribution.h"
#include "metrics/self_intersections.h"
#include "metrics/static_contact.h"

namespace vfsd {

/// The deformation a metric measures. Only `rest` and `deformed` are always there: `vfsd metrics` can
/// compare two mesh files without a scenario.
struct MetricInput {
  const Mesh* rest = nullptr;           ///< the rest mesh (validated by compute_metrics)
  const Positions* deformed = nullptr;  ///< #V×3 deformed positions over rest->F, rest vertex order
  const Regions* regions = nullptr;     ///< labels of the rest mesh; nullptr without a scenario
  const Problem* problem = nullptr;     ///< the problem deformed; nullptr without a scenario
  std::optional<double> amount;         ///< λ of the deformation; empty without a scenario
  /// The method defines a map of all of space (VFSD; MethodKind::SpaceDeformation): its flow can be
  /// sampled (field distortion with MetricOptions::vfsd_space_map) and compared with RK4 (reference_error).
  bool space_deformation = false;
  /// The method's deformed positions at any other amount (e.g. Deformer::deform): the static_contact
  /// metric samples the motion with it. Empty without a method (`vfsd metrics` of two files).
  PositionsAt positions_at;

  /// The problem's face_origin (a refined problem, Problem::face_origin); nullptr when there is none.
  const std::vector<int>* face_origin() const {
    return problem && !problem->face_origin.empty() ? &problem->face_origin : nullptr;
  }
  /// 1 for every face of rest->F with a support vertex; empty without regions.
  std::vector<unsigned char> support_faces() const;
};

/// The options of all metrics (each reads its own part). Defaults are those of `vfsd deform`.
struct MetricOptions {
  SelfIntersectionSettings intersections;  ///< defaults: max_pairs 1e6, keep_pairs false
  /// Defaults: voxel size = rest bbox diagonal / 100, exterior band 1 voxel, level-set volumes on
  /// (they are reported by the volume keys but computed with the field, so only when it is selected).
  FieldDistortionSettings field;
  /// field_distortion of a space deformation samples the method's own flow (F from the variational
  /// equation) instead of the harmonic extension every method gets. Default false, so the comparison
  /// stays uniform across methods. Caveat: VFSD moves the handle vertices by the closed-form motion,
  /// while its flow inside the handle's part of the volume (b < 1 there) is not that motion.
  bool vfsd_space_map = false;
  /// The first-contact search of the static_contact metric (defaults in static_contact.h).
  ContactSettings contact;
  /// The causes of the attribution metric (defaults in fold_attribution.h).
  AttributionSettings attribution;
  /// \throw InvalidInput naming the field (delegates to the nested settings).
  void validate() const;
};

/// One column of cells.csv (experiments and `vfsd compare`): its header and the dotted key inside the
/// metrics block; columns with a summary title also appear in summary.md as their worst value over a
/// scenario × method's amounts.
struct MetricColumn {
  enum class Worst { Max, MaxAbs };
  MetricColumn(std::string header_, std::string key_, std::string summary_title_ = "", Worst worst_ = Worst::Max,
               const char* format_ = "%.4g")
      : header(std::move(header_)), key(std::move(key_)), summary_title(std::move(summary_title_)), worst(worst_),
        format(format_) {}
  std::string header;         ///< e.g. "conformal_p95"
  std::string key;            ///< e.g. "surface_distortion.conformal_p95"
  std::string summary_title;  ///< e.g. "conformal p95 (max)"; empty: not in summary.md
  Worst worst;                ///< what "worst" means for summary.md (default Max)
  const char* format;         ///< printf format of summary.md (default "%.4g")
};

struct Metric {
  /// The name experiments list in "metrics" and `--metrics` takes (e.g. "volume", "distortion").
  std::string name;
  /// One line for `--help` and docs.
  std::string summary;
  /// Computed by `vfsd deform` and `vfsd metrics` when no --metrics list is given.
  bool default_on = true;
  /// Computed whatever the list says: cheap checks of what every method promises (region rigidity).
  bool always_on = false;
  /// The top-level keys of the metrics block this metric writes (all of them, null when undefined).
  std::vector<std::string> keys;
  /// The key of the reason string written when the figures are null (e.g. "volume_null_reason").
  std::string null_reason_key;
  /// Writes every key of `keys` into `block` (null with `null_reason_key` where not meaningful).
  /// \throw InvalidInput for inputs it cannot take; IoError for files it cannot write.
  std::function<void(const MetricInput&, const MetricOptions&, nlohmann::json& block)> compute;
  /// Columns of the tables; may be empty.
  std::vector<MetricColumn> columns;
  /// The metric's line(s) of the human summary from a metrics block (ends with '\n'); may be empty.
  std::function<std::string(const nlohmann::json& block)> summarize;

  /// Whether a list of metric names computes this metric: it is listed, or always_on.
  bool selected_by(const std::vector<std::string>& names) const;
};

namespace metric_format {
/// `block[key]` as text for summaries ("n/a" when missing or null), `precision` significant digits.
std::string value(const nlohmann::json& block, const std::string& key, int precision = 4);
/// "  (reason)" when `block` has a string at `key`, else "".
std::string reason(const nlohmann::json& block, const std::string& key);
/// An optional number as JSON (null when empty).
nlohmann::json optional(const std::optional<double>& v);
}  // namespace metric_format

}  // namespace vfsd
