#pragma once
/// \file regression.h
/// Golden records and their comparison (issue 19, docs/design.md "Regression suites"). A case's state
/// (status, the property values of regression_suite.h and a position fingerprint: the positions of a
/// fixed, evenly spread sample of vertices) is stored as one small JSON file per case, written
/// atomically and formatted for diffs (a number array on one line). `vfsd regress` compares the state
/// of every case of a run with its golden record: per property golden, now, tolerance and a verdict.

#include <array>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "mesh/mesh.h"
#include "sweep/regression_suite.h"

namespace vfsd::sweep {

/// Sampled deformed positions of a case.
struct Fingerprint {
  int vertices = 0;                             ///< vertex count of the mesh
  double diagonal = 0.0;                        ///< rest bounding-box diagonal
  std::vector<int> indices;                     ///< fingerprint_indices(vertices, samples)
  std::vector<std::array<double, 3>> positions; ///< deformed positions of those vertices
};

/// `samples` indices spread evenly over `pool` (all of it when it has ≤ samples entries): the
/// ⌊(k + ½)·|pool| / n⌋-th entries for k = 0 … n−1.
std::vector<int> spread_sample(const std::vector<int>& pool, int samples);

/// The fingerprint's vertices: half of `samples` spread over every vertex, half over `moving` (the
/// support, where a deformation differs between methods; the rest moves rigidly or not at all), in
/// ascending order without repeats. Depends on the mesh and the scenario's regions only, so golden and
/// now sample alike.
std::vector<int> fingerprint_indices(int vertices, const std::vector<int>& moving, int samples);

/// The fingerprint of deformed positions (positions rounded to 10 significant digits, as stored).
Fingerprint make_fingerprint(const Positions& rest, const Positions& deformed, const std::vector<int>& moving,
                             int samples);

/// The measured state of one case: what a golden record stores.
struct CaseState {
  std::string id, scenario, method;
  double amount = 0.0;
  std::string status = "ok";  ///< "ok" or "failed"
  std::string error;          ///< the failure message ("" when ok)
  /// Values by regression_property_names() index; the fingerprint entry is unused (null). Null: not
  /// measured (a metric without a value, band violations of a surface method, a failed cell).
  std::vector<std::optional<double>> values;
  std::optional<Fingerprint> fingerprint;  ///< null when the cell failed before a result existed
};

/// The state of a cell from its experiment record (runner.h), its fingerprint (nullopt when none) and
/// its speed ratio (deform time ÷ the reference cell's; nullopt when either is missing).
CaseState case_state(const nlohmann::json& record, const std::string& id, std::optional<Fingerprint> fingerprint,
                     std::optional<double> speed_ratio);

/// Golden record I/O. read_golden: \throw InvalidInput "PATH: problem" for a missing, unreadable or
/// malformed file (naming the path), and for one that cannot be right: its "case" is not the file's
/// stem (the case id) or a value is negative (every property stores a magnitude). write_golden writes atomically (core/atomic_file.h).
CaseState read_golden(const std::filesystem::path& path);
void write_golden(const std::filesystem::path& path, const CaseState& state);
/// The golden JSON text (diff-friendly layout; what write_golden writes).
std::string golden_text(const CaseState& state);

enum class Verdict { Better, Same, Worse, Broken };
const char* verdict_name(Verdict v);  ///< "better", "same", "worse", "broken"

/// One row of the report.
struct PropertyCheck {
  std::string property;  ///< "status" or a regression_property_names() entry
  std::string golden, now, tolerance;
  Verdict verdict = Verdict::Same;
  std::string note;      ///< why (e.g. "above max 1"), may be empty
  bool counts = true;    ///< false: reported only (speed without --fail-on-speed)
};

struct CaseReport {
  std::string id, scenario, method;
  double amount = 0.0;
  bool skipped = false;      ///< not run here (optional method or scenario unavailable)
  std::string skip_reason;
  std::vector<PropertyCheck> checks;
  /// A counted check is worse or broken.
  bool regressed() const;
  bool improved() const;     ///< a counted check is better
};

/// Compares `now` with `golden` under `properties`. `fail_on_speed`: a speed ratio now ÷ golden above
/// it is a counted regression (without it speed is reported only, judged by the property's tolerance).
CaseReport check_case(const CaseState& now, const CaseState& golden, const CaseProperties& properties,
                      std::optional<double> fail_on_speed);

/// The report table: one row per case and property (golden, now, tolerance, verdict), then totals.
std::string format_report(const std::vector<CaseReport>& reports);

/// JUnit XML: one testsuite (the suite's name), one testcase per case; regressions are <failure>s,
/// skipped cases <skipped/>, the case's rows in <system-out>.
std::string junit_xml(const std::string& suite, const std::vector<CaseReport>& reports, double elapsed_s);

/// What --update changes in a golden record: one line per property whose stored value changes, and
/// the fingerprint's movement; {"new golden record"} when `old` is null.
std::vector<std::string> golden_changes(const std::optional<CaseState>& old, const CaseState& now);

}  // namespace vfsd::sweep
