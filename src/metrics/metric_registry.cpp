#include "metrics/metric_registry.h"

#include <algorithm>
#include <sstream>

#include "core/errors.h"
#include "core/json_path.h"
#include "core/progress.h"
#include "core/timer.h"
#include "mesh/validate.h"

namespace vfsd {

// One line per metric; each factory lives in the metric's own file.
Metric volume_metric();
Metric self_intersections_metric();
Metric surface_distortion_metric();
Metric field_distortion_metric();
Metric region_checks_metric();
Metric reference_error_metric();
Metric hausdorff_metric();
Metric static_contact_metric();
Metric attribution_metric();

const std::vector<Metric>& metric_registry() {
  static const std::vector<Metric> table = {
      volume_metric(),        self_intersections_metric(), surface_distortion_metric(), field_distortion_metric(),
      region_checks_metric(), reference_error_metric(),    hausdorff_metric(),          static_contact_metric(),
      attribution_metric(),
  };
  return table;
}

const Metric* find_metric(const std::string& name) {
  for (const Metric& m : metric_registry())
    if (m.name == name) return &m;
  return nullptr;
}

std::vector<std::string> metric_names() {
  std::vector<std::string> names;
  for (const Metric& m : metric_registry()) names.push_back(m.name);
  return names;
}

std::vector<std::string> default_metric_names() {
  std::vector<std::string> names;
  for (const Metric& m : metric_registry())
    if (m.default_on) names.push_back(m.name);
  return names;
}

void require_known_metrics(const std::vector<std::string>& names, const std::string& what) {
  for (const auto& n : names) {
    if (find_metric(n)) continue;
    std::string valid;
    for (const auto& m : metric_names()) valid += (valid.empty() ? "" : ", ") + m;
    VFSD_THROW(InvalidInput, what, ": unknown metric '", n, "' (valid: ", valid, ")");
  }
}

namespace {

void validate_input(const MetricInput& in) {
  VFSD_CHECK(in.rest && in.deformed, "metrics: no rest mesh or no deformed positions given");
  const Mesh& rest = *in.rest;
  const Positions& deformed = *in.deformed;
  validate_mesh(rest, "metrics: rest mesh");
  VFSD_CHECK(deformed.rows() == rest.V.rows(), "metrics: the deformed mesh has ", deformed.rows(),
             " vertices, the rest mesh ", rest.V.rows(), " (both must list the same vertices in the same order)");
  for (Eigen::Index i = 0; i < deformed.rows(); ++i)
    VFSD_CHECK(deformed.row(i).allFinite(), "metrics: deformed vertex ", i, " is not finite (", deformed(i, 0),
               ", ", deformed(i, 1), ", ", deformed(i, 2), ")");
  VFSD_CHECK(!in.regions || static_cast<Eigen::Index>(in.regions->labels.size()) == rest.V.rows(), "metrics: ",
             in.regions ? in.regions->labels.size() : 0, " region labels for ", rest.V.rows(), " vertices");
}

}  // namespace

nlohmann::json compute_metrics(const std::vector<std::string>& names, const MetricInput& input,
                               const MetricOptions& options) {
  require_known_metrics(names, "metrics");
  options.validate();
  validate_input(input);
  nlohmann::json block = nlohmann::json::object();
  nlohmann::json timing = nlohmann::json::object();
  double total = 0.0;
  std::int64_t selected = 0;
  for (const Metric& m : metric_registry()) selected += m.selected_by(names) ? 1 : 0;
  const ProgressPhase phase("metrics", selected);  // a terminal's progress line (core/progress.h)
  for (const Metric& m : metric_registry()) {
    if (!m.selected_by(names)) {
      for (const auto& k : m.keys) block[k] = nullptr;
      block[m.null_reason_key] = "not requested";
      continue;
    }
    Stopwatch watch;
    {
      const ProgressPhase one(m.name, 1);
      m.compute(input, options, block);
    }
    progress_advance(1);
    const double ms = watch.elapsed_ms();
    timing[m.name] = ms;
    total += ms;
  }
  timing["total"] = total;
  block["timing_ms"] = timing;
  return block;
}

std::string summarize_metrics(const nlohmann::json& block) {
  std::string text;
  for (const Metric& m : metric_registry())
    if (m.summarize && !(block.contains(m.null_reason_key) && block[m.null_reason_key] == "not requested"))
      text += m.summarize(block);
  if (block.contains("timing_ms")) text += "  time            " + block["timing_ms"].dump() + " ms\n";
  return text;
}

std::vector<MetricColumn> metric_columns() {
  std::vector<MetricColumn> cols;
  for (const Metric& m : metric_registry()) cols.insert(cols.end(), m.columns.begin(), m.columns.end());
  return cols;
}

bool Metric::selected_by(const std::vector<std::string>& names) const {
  return always_on || std::find(names.begin(), names.end(), name) != names.end();
}

std::vector<unsigned char> MetricInput::support_faces() const {
  std::vector<unsigned char> touches;
  if (!regions) return touches;
  const Faces& F = rest->F;
  touches.assign(static_cast<std::size_t>(F.rows()), 0);
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) touches[f] |= regions->labels[F(f, k)] == Region::Support;
  return touches;
}

void MetricOptions::validate() const {
  intersections.validate();
  field.validate();
  contact.validate();
  attribution.validate();
}

namespace metric_format {

std::string value(const nlohmann::json& block, const std::string& key, int precision) {
  const nlohmann::json* v = json_at_path(block, key);
  if (!v || v->is_null()) return "n/a";
  std::ostringstream os;
  os.precision(precision);
  if (v->is_number_integer())
    os << v->get<long long>();
  else if (v->is_number())
    os << v->get<double>();
  else if (v->is_string())
    os << v->get<std::string>();
  else
    os << v->dump();
  return os.str();
}

std::string reason(const nlohmann::json& block, const std::string& key) {
  return block.contains(key) && block[key].is_string() ? "  (" + block[key].get<std::string>() + ")" : "";
}

nlohmann::json optional(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

}  // namespace metric_format

}  // namespace vfsd
