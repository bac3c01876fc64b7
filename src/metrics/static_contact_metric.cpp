// The "static_contact" metric: the first amount λ* at which the moving part (H ∪ I ∪ S) touches the static
// part (O ∪ Fx) along the motion λ ∈ [0, amount] (static_contact.h, docs/method.md §6.14), for every method:
// the baselines collide too. It deforms the method again at the time samples (MetricInput::positions_at),
// so it is not a default metric; experiments list it.
#include "metrics/metric.h"
#include "metrics/static_contact.h"

namespace vfsd {

namespace fmt = metric_format;

namespace {

constexpr const char* kKeys[] = {"contact_lambda",      "contact_lambda_safe",  "contact_point",
                                 "contact_faces",       "contact_regions",      "contact_pairs",
                                 "contact_pairs_at_amount", "contact_rest_pairs", "contact_evaluations",
                                 "contact_deform_ms",   "contact_check_ms"};

void compute_static_contact(const MetricInput& in, const MetricOptions& o, nlohmann::json& m) {
  for (const char* k : kKeys) m[k] = nullptr;
  m["contact_null_reason"] = nullptr;
  if (!in.regions) {
    m["contact_null_reason"] = "no regions (give a scenario)";
    return;
  }
  const StaticContactChecker checker(*in.rest, *in.regions);
  m["contact_rest_pairs"] = checker.rest_contacts();
  m["contact_pairs_at_amount"] = static_cast<long long>(checker.contacts(*in.deformed).size());
  if (!in.positions_at || !in.amount) {
    m["contact_null_reason"] = "no motion to sample (a deformed mesh, not a deformer to run at other amounts): only the deformed mesh was checked";
    return;
  }
  const ContactSearch s = search_first_contact(checker, in.positions_at, *in.amount, o.contact);
  const nlohmann::json j = contact_json(checker, s);
  m["contact_lambda"] = j["lambda_star"];
  m["contact_lambda_safe"] = j["lambda_safe"];
  m["contact_point"] = j["point"];
  m["contact_faces"] = j["faces"];
  m["contact_regions"] = j["regions"];
  m["contact_pairs"] = s.pairs;
  m["contact_evaluations"] = s.evaluations;
  m["contact_deform_ms"] = s.deform_ms;
  m["contact_check_ms"] = s.check_ms;
}

std::string summarize_static_contact(const nlohmann::json& m) {
  std::string line = "  static contact  ";
  if (m.contains("contact_lambda") && m["contact_lambda"].is_number())
    line += "first at amount " + fmt::value(m, "contact_lambda") + " (clean up to " +
            fmt::value(m, "contact_lambda_safe") + "): faces " + fmt::value(m, "contact_faces") + " " +
            fmt::value(m, "contact_regions") + " at " + fmt::value(m, "contact_point");
  else if (m.contains("contact_evaluations") && m["contact_evaluations"].is_number())
    line += "none along the motion";
  else
    line += "motion not searched";
  line += "; new pairs at this amount " + fmt::value(m, "contact_pairs_at_amount") + ", excluded at rest " +
          fmt::value(m, "contact_rest_pairs");
  if (m.contains("contact_evaluations") && m["contact_evaluations"].is_number())
    line += "; " + fmt::value(m, "contact_evaluations") + " samples, deform " + fmt::value(m, "contact_deform_ms") +
            " ms, check " + fmt::value(m, "contact_check_ms") + " ms";
  return line + fmt::reason(m, "contact_null_reason") + "\n";
}

}  // namespace

Metric static_contact_metric() {
  Metric m;
  m.name = "static_contact";
  m.summary = "first amount at which the moving part touches the static part (CGAL AABB tree, bisected samples)";
  m.default_on = false;
  m.keys.assign(std::begin(kKeys), std::end(kKeys));
  m.null_reason_key = "contact_null_reason";
  m.compute = compute_static_contact;
  m.columns = {{"contact_lambda", "contact_lambda", "first contact λ*"},
               {"contact_pairs_at_amount", "contact_pairs_at_amount", "static contact pairs (max)",
                MetricColumn::Worst::Max, "%.0f"}};
  m.summarize = summarize_static_contact;
  return m;
}

}  // namespace vfsd
