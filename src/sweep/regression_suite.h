#pragma once
/// \file regression_suite.h
/// The regression suite file (issue 19, docs/design.md "Regression suites"): an experiment (the
/// experiment file's keys, experiment_spec.h) plus, per case, the properties that must hold against a
/// golden record. Parsed strictly like the experiment file: unknown keys, wrong types and
/// out-of-range values are InvalidInput "FILE: key 'a.b': problem".
///
/// ```json
/// {
///   "name": "quick",
///   "description": "free text",                                  (optional)
///   "experiment": { ...an experiment file's keys... },           (paths relative to this file)
///   "golden": "golden/quick",                                    (folder of golden records; default
///                                                                 "<file stem>.golden" next to the file)
///   "fingerprint_samples": 256,                                  (vertices sampled, default 256)
///   "speed_reference": { "scenario": "box", "method": "vfsd", "amount": 1 },   (default: the first cell)
///   "properties": { "volume": { "max": 1.0, "tolerance": 1e-3 }, "fingerprint": { "tolerance": 1e-6 } },
///   "cases": [ { "method": "membrane", "properties": { "volume": { "max": 40 } } },
///              { "scenario": "comb", "method": "vfsd", "properties": { "flipped_faces": false } } ]
/// }
/// ```
/// Properties (all on by default, `false` turns one off; "max" is an absolute bound, null = none;
/// "tolerance" is how far from the golden value "now" may be and still be the same):
///   volume              |ΔV/V| in %                     max null, tolerance 1e-3 (percentage points)
///   self_intersections  new self-intersecting pairs     max null, tolerance 0
///   flipped_faces       flipped faces                   max null, tolerance 0
///   handle_rigidity     rigidity error of H ∪ I (× diagonal)   max 1e-6, tolerance 1e-9
///   fixed_drift         max drift of O ∪ Fx (× diagonal)       max 0, tolerance 0
///   band_violations     support vertices inside a tube         max 0, tolerance 0
///   fingerprint         max distance of the sampled vertices from their golden positions (× diagonal):
///                       tolerance 1e-6 (golden is 0 by definition; "max" not used)
///   speed               deform time ÷ the reference cell's, compared as now ÷ golden: tolerance 0.5
///                       (a factor within [1/1.5, 1.5] is the same); never fails without --fail-on-speed
/// Case rules apply in file order on top of "properties"; a rule matches on every key it gives
/// ("scenario" label, "method" name, "amount"). Within a property, a rule replaces the keys it names.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sweep/cells.h"
#include "sweep/experiment_spec.h"

namespace vfsd::sweep {

/// One property's settings for a case.
struct PropertyRule {
  bool enabled = true;
  std::optional<double> max;  ///< absolute bound on "now" (none when empty)
  double tolerance = 0.0;     ///< |now − golden| within it is "same"
};

/// The property names, in report order.
const std::vector<std::string>& regression_property_names();

/// The properties of one case, indexed like regression_property_names().
struct CaseProperties {
  std::vector<PropertyRule> rules;
  const PropertyRule& at(const std::string& property) const;
};

/// What a "properties" block or a case rule says about one property: only the keys it names.
struct PropertyPatch {
  std::optional<bool> enabled;      ///< `false` / `true`, or present as an object (true)
  bool sets_max = false;            ///< "max" given (a number or null)
  std::optional<double> max;
  std::optional<double> tolerance;
  void apply(PropertyRule& rule) const;
};

struct RegressionSuite {
  std::string name;
  std::string description;
  std::filesystem::path source;     ///< the suite file
  ExperimentSpec experiment;        ///< its "experiment", metrics completed with what the properties need
  std::filesystem::path golden_dir; ///< resolved
  int fingerprint_samples = 256;    ///< 1..100000
  std::optional<std::string> reference_scenario, reference_method;
  std::optional<double> reference_amount;
  /// The properties of a case (defaults, then "properties", then every matching rule in order).
  CaseProperties properties_of(const std::string& scenario, const std::string& method, double amount) const;

  /// A case rule: where it applies (every given key must match) and what it sets.
  struct Rule {
    std::optional<std::string> scenario, method;
    std::optional<double> amount;
    std::vector<std::pair<int, PropertyPatch>> patches;  ///< property index → patch
  };
  std::vector<PropertyRule> base;   ///< defaults with "properties" applied
  std::vector<Rule> rules;          ///< "cases", in file order
};

/// The case id of a cell: the cell id without its index ("box-vfsd-a1.0000"), stable when cells are
/// added to or removed from the suite; the golden record's file name.
std::string case_id(const Cell& cell);

/// Parses suite JSON text; `source` names the file in messages and anchors relative paths.
/// \throw InvalidInput "FILE: key 'a.b': problem".
RegressionSuite parse_suite(const std::string& json_text, const std::filesystem::path& source);

/// Reads and parses a suite file. \throw IoError if unreadable, InvalidInput if malformed.
RegressionSuite load_suite(const std::filesystem::path& path);

}  // namespace vfsd::sweep
