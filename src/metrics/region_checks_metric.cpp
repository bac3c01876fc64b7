// The "regions" metric: how rigidly H ∪ I moved and how far O ∪ Fx drifted (region_checks.h), both
// relative to the rest bounding-box diagonal; needs the scenario's regions.
#include "mesh/validate.h"
#include "metrics/metric.h"
#include "metrics/region_checks.h"

namespace vfsd {

namespace fmt = metric_format;

namespace {

void compute_region_checks(const MetricInput& in, const MetricOptions&, nlohmann::json& m) {
  m["handle_rigidity_error"] = nullptr;
  m["fixed_max_displacement"] = nullptr;
  if (!in.regions) {
    m["regions_null_reason"] = "no regions (give a scenario)";
    return;
  }
  std::vector<int> rigid, fixed;
  for (int v = 0; v < in.rest->num_vertices(); ++v) {
    const Region l = in.regions->labels[v];
    if (l == Region::Handle || l == Region::InnerBand) rigid.push_back(v);
    if (l == Region::OuterBand || l == Region::Fixed) fixed.push_back(v);
  }
  const double d = bounding_box_diagonal(in.rest->V);
  const double diag = d > 0.0 ? d : 1.0;
  if (!rigid.empty()) m["handle_rigidity_error"] = rigidity_error(in.rest->V, *in.deformed, rigid, diag);
  if (!fixed.empty()) m["fixed_max_displacement"] = max_displacement(in.rest->V, *in.deformed, fixed, diag);
  if (rigid.empty() || fixed.empty())
    m["regions_null_reason"] =
        rigid.empty() ? "the handle and inner band are empty" : "the outer band and fixed part are empty";
}

std::string summarize_region_checks(const nlohmann::json& m) {
  return "  regions         handle rigidity error " + fmt::value(m, "handle_rigidity_error") +
         ", fixed max displacement " + fmt::value(m, "fixed_max_displacement") + " (x bbox diagonal)" +
         fmt::reason(m, "regions_null_reason") + "\n";
}

}  // namespace

Metric region_checks_metric() {
  Metric m;
  m.name = "regions";
  m.summary = "rigidity error of H ∪ I and drift of O ∪ Fx, relative to the bbox diagonal (needs a scenario)";
  m.always_on = true;  // every method promises H ∪ I rigid and O ∪ Fx fixed: always checked
  m.keys = {"handle_rigidity_error", "fixed_max_displacement"};
  m.null_reason_key = "regions_null_reason";
  m.compute = compute_region_checks;
  m.columns = {{"handle_rigidity_error", "handle_rigidity_error"},
               {"fixed_max_displacement", "fixed_max_displacement"}};
  m.summarize = summarize_region_checks;
  return m;
}

}  // namespace vfsd
