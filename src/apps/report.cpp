#include "apps/report.h"

#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "mesh/validate.h"
#ifdef VFSD_HAVE_METRICS
#include "metrics/report.h"
#include "metrics/vfsd_space_map.h"
#endif

namespace vfsd::app {

using nlohmann::json;

json make_report(const Problem& problem, const Deformer& deformer, double amount, const DeformResult& result) {
  json r;
  r["scenario"] = problem.name;
  r["method"] = deformer.method();
  r["backend"] = deformer.backend();
  r["amount"] = amount;
  r["vertices"] = problem.rest.num_vertices();
  r["faces"] = problem.rest.num_faces();
  json regions;
  for (Region reg : {Region::Handle, Region::InnerBand, Region::Support, Region::OuterBand, Region::Fixed})
    regions[region_name(reg)] = problem.regions.count(reg);
  r["regions"] = regions;
  r["timing_ms"] = {{"setup", deformer.setup_ms()},
                    {"deform", result.deform_ms},
                    {"normals", result.normals_ms},
                    {"total", deformer.setup_ms() + result.deform_ms + result.normals_ms}};
  for (const auto& [key, ms] : deformer.timing_split_ms()) r["timing_ms"]["split_" + key] = ms;
  const auto info = deformer.backend_info();
  if (!info.empty()) {
    r["backend_info"] = json::object();
    for (const auto& [key, value] : info) r["backend_info"][key] = value;
  }
  if (result.integration) {
    const auto& s = *result.integration;
    r["integration"] = {{"steps_mean", s.steps_mean},
                        {"steps_max", s.steps_max},
                        {"rejected", s.rejected},
                        {"evaluations", s.evaluations},
                        {"band_violations", s.band_violations}};
  } else {
    r["integration"] = nullptr;
  }
  return r;
}

void add_metrics(json& report, const Problem& problem, const Positions& deformed, const MetricsSelection& selection) {
  json m = report.contains("metrics") ? report["metrics"] : json::object();
#ifdef VFSD_HAVE_METRICS
  // VFSD is a space deformation: on request, build φ from the problem so the field distortion
  // samples the true flow (same field and integrator) instead of an extension.
  SpaceMap vfsd_map;
  const SpaceMap* space_map = nullptr;
  if (selection.vfsd_space_map && report.contains("method") && report["method"].is_string() &&
      report["method"].get<std::string>().rfind("vfsd", 0) == 0 && report.contains("amount") &&
      report["amount"].is_number()) {
    vfsd_map = make_vfsd_space_map(problem, report["amount"].get<double>());
    space_map = &vfsd_map;
  }
  MetricsSettings settings;
  settings.field_distortion = selection.field_distortion;
  const MetricsReport mr = evaluate_metrics(problem.rest, deformed, &problem.regions, settings, space_map);
  const json full = metrics_to_json(mr);
  for (const auto& [key, value] : full.items()) m[key] = value;
  if (!selection.field_distortion)
    m["field_distortion_null_reason"] = "not requested (vfsd deform --field-distortion, or vfsd metrics)";
#else
  (void)selection;
  const MeshReport mr = analyze_mesh(problem.rest);
  if (mr.closed()) {
    const double v0 = signed_volume(problem.rest.V, problem.rest.F);
    const double v1 = signed_volume(deformed, problem.rest.F);
    m["volume_rest"] = v0;
    m["volume_deformed"] = v1;
    m["volume_change_pct"] = 100.0 * (v1 - v0) / v0;
  } else {
    m["volume_rest"] = nullptr;
    m["volume_deformed"] = nullptr;
    m["volume_change_pct"] = nullptr;
    m["volume_null_reason"] = "the rest mesh is not closed (" + std::to_string(mr.boundary_edges) +
                              " boundary edges, " + std::to_string(mr.non_manifold_edges) + " non-manifold edges)";
  }
#endif
  report["metrics"] = m;
}

namespace {
/// Path of the first non-finite number below `j` ("" if none), as "a.b[2].c".
bool find_non_finite(const json& j, std::string& path, double& value) {
  if (j.is_number_float()) {
    value = j.get<double>();
    return !std::isfinite(value);
  }
  if (j.is_object()) {
    for (const auto& [key, child] : j.items()) {
      std::string sub;
      if (find_non_finite(child, sub, value)) {
        path = key;
        if (!sub.empty() && sub[0] != '[') path += '.';
        path += sub;
        return true;
      }
    }
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string sub;
      if (find_non_finite(j[i], sub, value)) {
        path = "[";
        path += std::to_string(i);
        path += ']';
        if (!sub.empty() && sub[0] != '[') path += '.';
        path += sub;
        return true;
      }
    }
  }
  return false;
}
}  // namespace

void require_finite_json(const json& j, const std::string& what) {
  std::string path;
  double value = 0.0;
  if (find_non_finite(j, path, value))
    VFSD_THROW(SolverFailure, what, ": non-finite number (", value, ") at key '", path.empty() ? "(root)" : path,
               "'; nothing written");
}

std::string summarize_report(const json& r) {
  std::ostringstream os;
  os.precision(4);
  os << r["scenario"].get<std::string>() << "  method " << r["method"].get<std::string>() << " ("
     << r["backend"].get<std::string>() << "), amount " << r["amount"].get<double>() << "\n";
  os << "  mesh      " << r["vertices"] << " vertices, " << r["faces"] << " faces\n";
  const auto& g = r["regions"];
  os << "  regions   handle " << g["handle"] << ", inner_band " << g["inner_band"] << ", support "
     << g["support"] << ", outer_band " << g["outer_band"] << ", fixed " << g["fixed"] << "\n";
  const auto& t = r["timing_ms"];
  os << std::fixed;
  os.precision(2);
  os << "  time      setup " << t["setup"].get<double>() << " ms, deform " << t["deform"].get<double>()
     << " ms, normals " << t["normals"].get<double>() << " ms\n";
  if (!r["integration"].is_null()) {
    const auto& s = r["integration"];
    os << "  integr.   steps mean " << s["steps_mean"].get<double>() << ", max " << s["steps_max"]
       << ", rejected " << s["rejected"] << ", evaluations " << s["evaluations"] << ", band violations "
       << s["band_violations"] << "\n";
  }
  if (r.contains("metrics")) {
    const auto& m = r["metrics"];
    os << std::scientific;
    os.precision(3);
    if (!m["volume_change_pct"].is_null())
      os << "  volume    rest " << m["volume_rest"].get<double>() << ", deformed " << m["volume_deformed"].get<double>()
         << ", dV/V " << m["volume_change_pct"].get<double>() / 100.0 << "\n";
    else
      os << "  volume    n/a: " << m.value("volume_null_reason", std::string("?")) << "\n";
    // The rest of the metrics block, when the metrics module filled it.
    auto number = [&](const char* key) -> std::string {
      if (!m.contains(key) || !m[key].is_number()) return "n/a";
      std::ostringstream v;
      v.precision(3);
      if (m[key].is_number_integer()) v << m[key].get<long long>();
      else v << m[key].get<double>();
      return v.str();
    };
    if (m.contains("self_intersections_new"))
      os << "  fold-over new self-intersections " << number("self_intersections_new") << " (rest "
         << number("self_intersections_rest") << "), flipped faces " << number("flipped_faces") << "\n";
    if (m.contains("handle_rigidity_error"))
      os << "  regions   handle rigidity error " << number("handle_rigidity_error") << ", fixed drift "
         << number("fixed_max_displacement") << " (x bbox diagonal)\n";
    if (m.contains("surface_distortion") && m["surface_distortion"].is_object() &&
        m["surface_distortion"].contains("conformal_p95") && m["surface_distortion"]["conformal_p95"].is_number())
      os << "  distort.  conformal p95 " << m["surface_distortion"]["conformal_p95"].get<double>() << ", area log max "
         << m["surface_distortion"].value("area_log_max", 0.0) << "\n";
  }
  return os.str();
}

}  // namespace vfsd::app
