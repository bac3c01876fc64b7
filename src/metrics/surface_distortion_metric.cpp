// The "distortion" metric: per-triangle area and conformal distortion of the surface, and flipped
// faces (surface_distortion.h), over all faces and over the faces that touch the support.
#include "metrics/metric.h"
#include "metrics/surface_distortion.h"

namespace vfsd {

namespace fmt = metric_format;

namespace {

nlohmann::json stats_json(const DistortionStats& s) {
  if (s.faces == 0) return nullptr;
  return {{"area_log_mean", s.area_log_mean}, {"area_log_max", s.area_log_max},
          {"conformal_mean", s.conformal_mean}, {"conformal_p95", s.conformal_p95},
          {"conformal_max", s.conformal_max}, {"faces", s.faces}};
}

void compute_surface_distortion(const MetricInput& in, const MetricOptions&, nlohmann::json& m) {
  const std::vector<unsigned char> support_face = in.support_faces();
  const SurfaceDistortion s = evaluate_surface_distortion(*in.rest, *in.deformed, in.regions ? &support_face : nullptr);
  m["flipped_faces"] = s.flipped_faces;
  m["flipped_faces_vs_rest"] = s.flipped_faces_vs_rest;
  nlohmann::json sd = stats_json(s.all);
  if (!sd.is_null()) {
    sd["collapsed_faces"] = s.collapsed_faces;
    sd["degenerate_rest_faces"] = s.degenerate_rest_faces;
    sd["support"] = stats_json(s.support);
  }
  m["surface_distortion"] = sd;
  if (sd.is_null()) m["surface_distortion_null_reason"] = "no non-degenerate face";
}

std::string stats_line(const nlohmann::json& s) {
  return "|ln area| mean " + fmt::value(s, "area_log_mean") + " max " + fmt::value(s, "area_log_max") +
         ", conformal mean " + fmt::value(s, "conformal_mean") + " p95 " + fmt::value(s, "conformal_p95") + " max " +
         fmt::value(s, "conformal_max");
}

std::string summarize_surface_distortion(const nlohmann::json& m) {
  std::string text = "  flipped faces   " + fmt::value(m, "flipped_faces") +
                     " (vs unaligned rest normals: " + fmt::value(m, "flipped_faces_vs_rest") + ")\n";
  if (!m.contains("surface_distortion") || m["surface_distortion"].is_null()) return text + "  surface         n/a\n";
  const auto& s = m["surface_distortion"];
  text += "  surface         " + stats_line(s) + "\n";
  if (s.contains("support") && !s["support"].is_null())
    text += "    support       " + stats_line(s["support"]) + " (" + fmt::value(s["support"], "faces") + " faces)\n";
  return text;
}

}  // namespace

Metric surface_distortion_metric() {
  Metric m;
  m.name = "distortion";
  m.summary = "per-triangle area and conformal distortion, flipped faces (all faces and the support's)";
  m.keys = {"flipped_faces", "flipped_faces_vs_rest", "surface_distortion"};
  m.null_reason_key = "surface_distortion_null_reason";
  m.compute = compute_surface_distortion;
  m.columns = {{"flipped_faces", "flipped_faces", "flipped (max)", MetricColumn::Worst::Max, "%.0f"},
               {"area_log_max", "surface_distortion.area_log_max"},
               {"conformal_p95", "surface_distortion.conformal_p95", "conformal p95 (max)"}};
  m.summarize = summarize_surface_distortion;
  return m;
}

}  // namespace vfsd
