// The "volume" metric: CGAL enclosed volumes of the rest and deformed meshes (volume.h), and the
// OpenVDB level-set volumes that the field distortion computes alongside (reported here, null unless
// field_distortion ran).
#include "metrics/metric.h"
#include "metrics/volume.h"

namespace vfsd {

namespace fmt = metric_format;

namespace {

void compute_volume(const MetricInput& in, const MetricOptions&, nlohmann::json& m) {
  const VolumeMetrics v = evaluate_volume(*in.rest, *in.deformed);
  m["volume_rest"] = fmt::optional(v.rest);
  m["volume_deformed"] = fmt::optional(v.deformed);
  m["volume_change_pct"] = fmt::optional(v.change_pct);
  if (!v.null_reason.empty()) m["volume_null_reason"] = v.null_reason;
  // Filled in by field_distortion when it runs after this metric (registry order).
  m["volume_levelset_rest"] = nullptr;
  m["volume_levelset_deformed"] = nullptr;
  m["volume_levelset_change_pct"] = nullptr;
  m["volume_levelset_null_reason"] = "computed with field_distortion, which was not requested";
}

std::string summarize_volume(const nlohmann::json& m) {
  std::string text = "  volume          rest " + fmt::value(m, "volume_rest", 7) + ", deformed " +
                     fmt::value(m, "volume_deformed", 7) + ", dV/V " + fmt::value(m, "volume_change_pct") + " %" +
                     fmt::reason(m, "volume_null_reason") + "\n";
  // The level-set volumes come with the field distortion: shown when it ran.
  if (m.contains("volume_levelset_rest") && !m["volume_levelset_rest"].is_null())
    text += "  level-set vol.  rest " + fmt::value(m, "volume_levelset_rest", 7) + ", deformed " +
            fmt::value(m, "volume_levelset_deformed", 7) + ", change " +
            fmt::value(m, "volume_levelset_change_pct") + " %\n";
  return text;
}

}  // namespace

Metric volume_metric() {
  Metric m;
  m.name = "volume";
  m.summary = "enclosed volume of rest and deformed mesh (CGAL), relative change in %";
  m.keys = {"volume_rest",          "volume_deformed",          "volume_change_pct",
            "volume_levelset_rest", "volume_levelset_deformed", "volume_levelset_change_pct"};
  m.null_reason_key = "volume_null_reason";
  m.compute = compute_volume;
  m.columns = {{"volume_change_pct", "volume_change_pct", "max \\|ΔV/V\\| %", MetricColumn::Worst::MaxAbs, "%.3g"}};
  m.summarize = summarize_volume;
  return m;
}

}  // namespace vfsd
