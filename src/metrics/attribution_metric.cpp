// The "attribution" metric: the cause of every new self-intersecting pair and every flipped face
// (fold_attribution.h: rest_adjacent, collision, discretisation, other) with the facts behind it. It
// recomputes the self-intersections (keeping the pair lists) and the flip test of surface distortion.
#include "metrics/fold_attribution.h"
#include "metrics/metric.h"
#include "metrics/self_intersections.h"

namespace vfsd {

namespace fmt = metric_format;

namespace {

constexpr const char* kKeys[] = {"attribution_pairs",        "attribution_flipped",
                                 "attribution_pairs_by_regions", "attribution_list",
                                 "attribution_chord_epsilon", "attribution_chord_null_reason"};

void compute_attribution(const MetricInput& in, const MetricOptions& o, nlohmann::json& m) {
  SelfIntersectionSettings keep = o.intersections;
  keep.keep_pairs = true;
  const SelfIntersectionMetrics si = evaluate_self_intersections(*in.rest, *in.deformed, keep, in.face_origin());
  if (!si.available) {
    for (const char* k : kKeys) m[k] = nullptr;
    m["attribution_null_reason"] = si.null_reason;
    return;
  }
  const FoldAttribution a = attribute_folds(si, attribution_input(in), o.attribution);
  m.update(attribution_json(a, o.attribution));
  m["attribution_null_reason"] = si.capped ? nlohmann::json("pair lists capped at max_pairs: counts are lower bounds")
                                           : nlohmann::json(nullptr);
}

std::string counts_line(const nlohmann::json& m, const std::string& key, bool with_collision) {
  std::string s = fmt::value(m, key + ".total") + " (rest-adjacent " + fmt::value(m, key + ".rest_adjacent");
  if (with_collision)
    s += ", collision " + fmt::value(m, key + ".collision") + ", piecewise " + fmt::value(m, key + ".piecewise");
  return s + ", discretisation " + fmt::value(m, key + ".discretisation") + ", other " + fmt::value(m, key + ".other") +
         ")";
}

std::string summarize_attribution(const nlohmann::json& m) {
  std::string s = "  attribution     new pairs " + counts_line(m, "attribution_pairs", true) + ", flipped " +
                  counts_line(m, "attribution_flipped", false) + "; discretisation: chord deviation > " +
                  fmt::value(m, "attribution_chord_epsilon") + " x bbox diagonal" +
                  fmt::reason(m, "attribution_chord_null_reason") + fmt::reason(m, "attribution_null_reason") + "\n";
  if (m.contains("attribution_pairs_by_regions") && m["attribution_pairs_by_regions"].is_object() &&
      !m["attribution_pairs_by_regions"].empty()) {
    s += "    pairs by regions";
    for (const auto& [k, n] : m["attribution_pairs_by_regions"].items()) s += "  " + k + " " + n.dump();
    s += "\n";
  }
  return s;
}

}  // namespace

Metric attribution_metric() {
  Metric m;
  m.name = "attribution";
  m.summary = "cause of each new intersecting pair and flipped face (rest-adjacent, collision, piecewise, discretisation, other)";
  m.default_on = false;
  m.keys.assign(std::begin(kKeys), std::end(kKeys));
  m.null_reason_key = "attribution_null_reason";
  m.compute = compute_attribution;
  m.columns = {
      {"pairs_discretisation", "attribution_pairs.discretisation", "pairs: discretisation (max)",
       MetricColumn::Worst::Max, "%.0f"},
      {"pairs_rest_adjacent", "attribution_pairs.rest_adjacent", "pairs: rest-adjacent (max)", MetricColumn::Worst::Max,
       "%.0f"},
      {"pairs_collision", "attribution_pairs.collision", "pairs: collision (max)", MetricColumn::Worst::Max, "%.0f"},
      {"pairs_piecewise", "attribution_pairs.piecewise", "pairs: piecewise (max)", MetricColumn::Worst::Max, "%.0f"},
      {"pairs_other", "attribution_pairs.other", "pairs: other (max)", MetricColumn::Worst::Max, "%.0f"},
      {"flipped_discretisation", "attribution_flipped.discretisation", "flipped: discretisation (max)",
       MetricColumn::Worst::Max, "%.0f"}};
  m.summarize = summarize_attribution;
  return m;
}

}  // namespace vfsd
