#pragma once
/// \file experiment_spec.h
/// The JSON experiment file (issue 6): a sweep of scenarios × methods × amounts with repetitions and
/// the metrics to compute. Parsed strictly, like the scenario file: unknown keys, wrong types, missing
/// fields and out-of-range values are InvalidInput "FILE: key 'a.b': problem".
///
/// ```json
/// {
///   "name": "comparison",
///   "description": "free text",                                       (optional)
///   "scenarios": [ "scenarios/cylinder_bend90.json",                  (relative to this file)
///                  { "file": "../datasets/scenarios/dragon.json",
///                    "label": "dragon",                               (default: the file's stem)
///                    "optional": true,                                (missing file: cells skipped, warning)
///                    "mesh": "builtin:cylinder?segments=128&rings=160",  (replaces the scenario's mesh)
///                    "tolerance": 1e-4,                               (replaces integration.tolerance)
///                    "inner_weight": 2,                               (replaces boundaries.inner.weight)
///                    "methods": ["vfsd", "membrane"],                 (subset of the experiment's methods)
///                    "paper": { "vertices": 47296, "integration_vps": 788267, "normals_vps": 647890 } } ],
///   "methods": [ "vfsd", { "name": "vfsd-glsl", "optional": true } ],  (optional: unknown → skipped)
///   "amounts": [0.25, 0.5, 1] | { "from": 0, "to": 1, "steps": 4 },   (steps intervals: 5 values)
///   "repetitions": 3,                                                 (timed deform() repeats, ≥ 1)
///   "metrics": ["volume", "self_intersections", "distortion", "field_distortion", "reference_error",
///               "hausdorff"],                                         (metric registry names; "regions"
///                                                                     is always computed)
///   "space_map": false,                                               (field_distortion of VFSD: its flow)
///   "reports": ["summary", "table1", "scaling"],                      (post-processing, default summary)
///   "output": "../results/comparison"                                 (default -o, relative to this file)
/// }
/// ```

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vfsd::sweep {

/// One scenario entry of the experiment.
struct ScenarioEntry {
  std::filesystem::path file;         ///< scenario file, resolved against the experiment file's folder
  std::string label;                  ///< short name used in cell ids and tables (default: file stem)
  bool optional = false;              ///< a missing file skips its cells with a warning instead of failing
  std::optional<std::string> mesh;    ///< replaces the scenario's "mesh" (builtin spec or path; paths
                                      ///< resolved against the experiment file's folder)
  /// Replaces the scenario's integration.tolerance (> 0): the same scenario at another DOPRI5 tolerance
  /// (regression suites run VFSD at two; a 1000× looser one is the perturbation their tests detect).
  std::optional<double> tolerance;
  std::optional<double> inner_weight; ///< replaces the scenario's boundaries.inner.weight (> 0)
  std::vector<std::string> methods;   ///< when non-empty: only these of the experiment's methods
  std::map<std::string, double> paper;///< reference figures (e.g. Table 1): vertices, integration_vps, normals_vps
};

/// One method entry.
struct MethodEntry {
  std::string name;        ///< docs/design.md method name ("vfsd", "vfsd-glsl", "membrane", ...)
  bool optional = false;   ///< the method factory refusing it (not in this build) skips its cells
};

/// The metric names accepted in "metrics": those of the metric registry (metrics/metric_registry.h).
/// Defined in known_metric_names.cpp, apart from the parser, so the parser's fuzz target
/// (tests/fuzz) can link it without the metrics.
const std::vector<std::string>& known_metric_names();
/// The registered name of a method name or alias ("kelvinlets" → "kelvinlet"; an unknown name is
/// returned as given), for the duplicate check; defined in known_metric_names.cpp for the same reason.
std::string canonical_method_name(const std::string& name_or_alias);
/// The post-processing report names accepted in "reports".
const std::vector<std::string>& known_report_names();

struct ExperimentSpec {
  std::string name;                       ///< required
  std::string description;                ///< optional free text
  std::filesystem::path source;           ///< the experiment file (empty when parsed from text)
  std::vector<ScenarioEntry> scenarios;   ///< ≥ 1, labels unique
  std::vector<MethodEntry> methods;       ///< ≥ 1, names unique
  std::vector<double> amounts;            ///< ≥ 1 finite values, in file order
  int repetitions = 3;                    ///< timed deform() repeats per cell, 1..1000. Default 3.
  std::vector<std::string> metrics = {"volume", "self_intersections", "distortion"};  ///< default
  /// field_distortion of a space deformation (VFSD) samples the method's own flow instead of the harmonic
  /// extension every method gets (MetricOptions::vfsd_space_map). Default false, as in `vfsd deform`.
  bool space_map = false;
  std::vector<std::string> reports = {"summary"};  ///< "summary" is always written
  std::optional<std::filesystem::path> output;     ///< default output folder (resolved)
};

/// Parses experiment JSON text; `source` names the file in messages and anchors relative paths.
/// \throw InvalidInput "FILE: key 'a.b': problem" for every malformed or invalid field.
ExperimentSpec parse_experiment(const std::string& json_text, const std::filesystem::path& source);

/// Reads and parses an experiment file. \throw IoError if unreadable, InvalidInput if malformed.
ExperimentSpec load_experiment(const std::filesystem::path& path);

}  // namespace vfsd::sweep
