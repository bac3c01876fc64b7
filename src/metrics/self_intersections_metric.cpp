// The "self_intersections" metric: face pairs that intersect at rest, after the deformation, and new
// ones (self_intersections.h), also in the strict sense that ignores pairs sharing a vertex.
#include "metrics/metric.h"
#include "metrics/self_intersections.h"

namespace vfsd {

namespace fmt = metric_format;

namespace {

constexpr const char* kKeys[] = {"self_intersections_rest",         "self_intersections_deformed",
                                 "self_intersections_new",          "self_intersections_rest_strict",
                                 "self_intersections_deformed_strict", "self_intersections_new_strict",
                                 "degenerate_faces_rest",           "degenerate_faces_deformed"};

void compute_self_intersections(const MetricInput& in, const MetricOptions& o, nlohmann::json& m) {
  const SelfIntersectionMetrics s = evaluate_self_intersections(*in.rest, *in.deformed, o.intersections, in.face_origin());
  if (!s.available) {
    for (const char* k : kKeys) m[k] = nullptr;
    m["self_intersections_capped"] = nullptr;
    m["self_intersections_null_reason"] = s.null_reason;
    return;
  }
  const long long vals[] = {s.rest_pairs,  s.deformed_pairs, s.new_pairs,       s.rest_strict,
                            s.deformed_strict, s.new_strict, s.rest_degenerate, s.deformed_degenerate};
  for (int k = 0; k < 8; ++k) m[kKeys[k]] = vals[k];
  m["self_intersections_capped"] = s.capped;
}

std::string summarize_self_intersections(const nlohmann::json& m) {
  return "  intersections   rest " + fmt::value(m, "self_intersections_rest") + " (strict " +
         fmt::value(m, "self_intersections_rest_strict") + "), deformed " +
         fmt::value(m, "self_intersections_deformed") + " (strict " +
         fmt::value(m, "self_intersections_deformed_strict") + "), new " + fmt::value(m, "self_intersections_new") +
         " (strict " + fmt::value(m, "self_intersections_new_strict") + ")" +
         fmt::reason(m, "self_intersections_null_reason") + "\n";
}

}  // namespace

Metric self_intersections_metric() {
  Metric m;
  m.name = "self_intersections";
  m.summary = "intersecting face pairs at rest, deformed and new (CGAL box intersection + exact predicates)";
  m.keys.assign(std::begin(kKeys), std::end(kKeys));
  m.keys.push_back("self_intersections_capped");
  m.null_reason_key = "self_intersections_null_reason";
  m.compute = compute_self_intersections;
  m.columns = {
      {"self_intersections_new", "self_intersections_new", "new self-int. (max)", MetricColumn::Worst::Max, "%.0f"}};
  m.summarize = summarize_self_intersections;
  return m;
}

}  // namespace vfsd
