#include "sweep/deformation_report.h"

#include <cmath>
#include <sstream>

#include "core/errors.h"
#include "methods/method_registry.h"
#include "metrics/metric_registry.h"

namespace vfsd {

using nlohmann::json;

json refinement_json(const RefineReport& rr) {
  json rounds = json::array();
  for (const RefineRound& x : rr.rounds)
    rounds.push_back({{"evaluated", x.evaluated},
                      {"max_deviation", x.max_deviation},
                      {"marked_chord", x.marked_chord},
                      {"marked_relative", x.marked_relative},
                      {"marked_normal", x.marked_normal},
                      {"normal_angle_max_deg", x.normal_angle_max_deg},
                      {"faces_over_angle", x.faces_over_angle},
                      {"added", x.added},
                      {"unsplittable", x.unsplittable},
                      {"blocked", x.blocked},
                      {"floored", x.floored},
                      {"marked_fold", x.marked_fold}});
  return {{"epsilon", rr.settings.epsilon},
          {"max_vertices", rr.settings.max_vertices},
          {"relative", rr.settings.relative},
          {"normal_angle_deg", rr.settings.normal_angle_deg},
          {"noise_factor", rr.settings.noise_factor},
          {"split_deformed", rr.settings.split_deformed},
          {"coherent_steps", rr.settings.coherent_steps},
          {"fold_rounds", rr.settings.fold_rounds},
          {"vertices_before", rr.vertices_before},
          {"vertices_after", rr.vertices_after},
          {"faces_before", rr.faces_before},
          {"faces_after", rr.faces_after},
          {"epsilon_reached", rr.epsilon_reached},
          {"normal_angle_p95_deg", rr.normal_angle_p95_deg},
          {"normal_angle_max_deg", rr.normal_angle_max_deg},
          {"stop_reason", rr.stop_reason},
          {"unsplittable_edges", rr.unsplittable_edges},
          {"unsplittable_reason", rr.unsplittable_reason.empty() ? json(nullptr) : json(rr.unsplittable_reason)},
          {"blocked_edges", rr.blocked_edges},
          {"gradient_retried", rr.gradient_retried},
          {"gradient_failed", rr.gradient_failed},
          {"gradient_reason", rr.gradient_reason.empty() ? json(nullptr) : json(rr.gradient_reason)},
          {"integration_noise", rr.integration_noise},
          {"noise_floor", rr.noise_floor},
          {"floored_edges", rr.floored_edges},
          {"fold_rounds_run", rr.fold_rounds_run},
          {"fold_faces_left", rr.fold_faces_left < 0 ? json(nullptr) : json(rr.fold_faces_left)},
          {"coherent_rk4_steps", rr.coherent_rk4_steps},
          {"coherent_error", rr.coherent_error},
          {"adaptive_vertices", rr.adaptive_vertices},
          {"adaptive_floored_edges", rr.adaptive_floored_edges},
          {"adaptive_ms", rr.adaptive_ms},
          {"path_lines", rr.path_lines},
          {"ms", rr.ms},
          {"rounds", rounds}};
}

json deformation_report(const Problem& prepared, const Deformer& deformer, double amount, const DeformResult& result) {
  const Problem& problem = deformer.result_problem() ? *deformer.result_problem() : prepared;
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
  if (const RefineReport* rr = deformer.refinement()) r["refinement"] = refinement_json(*rr);
  r["integration"] = nullptr;
  if (result.integration) {
    const auto& s = *result.integration;
    r["integration"] = {{"steps_mean", s.steps_mean},
                        {"steps_max", s.steps_max},
                        {"rejected", s.rejected},
                        {"evaluations", s.evaluations},
                        {"band_violations", s.band_violations}};
  }
  return r;
}

json measured_report(const Problem& prepared, const Deformer& deformer, double amount, const DeformResult& result,
                     const std::vector<std::string>& metrics, const MetricOptions& options,
                     const PositionsAt& positions_at) {
  const Problem& problem = deformer.result_problem() ? *deformer.result_problem() : prepared;
  json r = deformation_report(problem, deformer, amount, result);
  MetricInput in;
  in.rest = &problem.rest;
  in.deformed = &result.positions;
  in.regions = &problem.regions;
  in.problem = &problem;
  in.amount = amount;
  in.positions_at = positions_at;
  // A deformer outside the registry (a user's own) is measured as a surface method.
  const MethodInfo* method = find_method(deformer.method());
  in.space_deformation = method != nullptr && method->kind == MethodKind::SpaceDeformation;
  r["metrics"] = compute_metrics(metrics, in, options);
  return r;
}

std::string result_failure(const DeformResult& result, const std::string& method) {
  try {
    require_finite_result(result, method);
  } catch (const SolverFailure& e) {
    return e.what();
  }
  if (result.integration && result.integration->band_violations > 0)
    return detail::concat(result.integration->band_violations,
                          " support vertices ended inside a tube (the tubes nearly touch, or the path lines are "
                          "integrated too coarsely: a tighter integration.tolerance or more rk4 steps)");
  return "";
}

namespace {

/// Path of the first non-finite number below `j` ("" if none), as "a.b[2].c".
bool find_non_finite(const json& j, std::string& path, double& value) {
  if (j.is_number_float()) {
    value = j.get<double>();
    return !std::isfinite(value);
  }
  const auto descend = [&](const std::string& step, const json& child) {
    std::string sub;
    if (!find_non_finite(child, sub, value)) return false;
    path = step;
    if (!sub.empty() && sub[0] != '[') path += '.';
    path += sub;
    return true;
  };
  if (j.is_object())
    for (const auto& [key, child] : j.items())
      if (descend(key, child)) return true;
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i)
      if (descend("[" + std::to_string(i) + "]", j[i])) return true;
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
  os << "  regions   handle " << g["handle"] << ", inner_band " << g["inner_band"] << ", support " << g["support"]
     << ", outer_band " << g["outer_band"] << ", fixed " << g["fixed"] << "\n";
  const auto& t = r["timing_ms"];
  os << std::fixed;
  os.precision(2);
  os << "  time      setup " << t["setup"].get<double>() << " ms, deform " << t["deform"].get<double>()
     << " ms, normals " << t["normals"].get<double>() << " ms\n";
  if (!r["integration"].is_null()) {
    const auto& s = r["integration"];
    os << "  integr.   steps mean " << s["steps_mean"].get<double>() << ", max " << s["steps_max"] << ", rejected "
       << s["rejected"] << ", evaluations " << s["evaluations"] << ", band violations " << s["band_violations"]
       << "\n";
  }
  if (r.contains("contact") && r["contact"].is_object()) {
    const auto& c = r["contact"];
    os.unsetf(std::ios::fixed);
    os.precision(6);
    if (c.value("stopped_at_contact", false))
      os << "  contact   stopped at amount " << r["amount"].get<double>() << " of " << c["requested_amount"].get<double>()
         << ": first contact with the static part at " << c["lambda_star"].get<double>() << " (faces "
         << c["faces"].dump() << " " << c["regions"].dump() << ")\n";
    else if (c.value("contact", false))
      os << "  contact   with the static part from amount " << c["lambda_star"].get<double>() << "\n";
    else
      os << "  contact   none with the static part (" << c["evaluations"] << " samples, "
         << c["deform_ms"].get<double>() + c["check_ms"].get<double>() << " ms)\n";
  }
  if (r.contains("refinement")) {
    const auto& f = r["refinement"];
    std::string added;
    for (const auto& x : f["rounds"]) added += (added.empty() ? "" : " ") + std::to_string(x["added"].get<long long>());
    os << "  refine    " << f["vertices_before"] << " -> " << f["vertices_after"] << " vertices (added per round: "
       << added << "), epsilon reached " << std::scientific << f["epsilon_reached"].get<double>() << std::fixed
       << " (target " << std::scientific << f["epsilon"].get<double>() << std::fixed << "), normal angle p95 "
       << f["normal_angle_p95_deg"].get<double>() << " max " << f["normal_angle_max_deg"].get<double>()
       << " deg, stop " << f["stop_reason"].get<std::string>() << ", " << f["ms"].get<double>() << " ms\n";
    if (f.contains("noise_floor"))
      os << "  refine    integration noise " << std::scientific << f["integration_noise"].get<double>()
         << ", noise floor " << f["noise_floor"].get<double>() << std::fixed << " x bbox diagonal ("
         << f["floored_edges"] << " edges over a criterion below it in the last round)\n";
    if (f.value("unsplittable_edges", 0LL) > 0)
      os << "  refine    " << f["unsplittable_edges"] << " unsplittable edges (" << f["blocked_edges"]
         << " marks left unsplit): " << f["unsplittable_reason"].get<std::string>() << "\n";
    if (f.value("gradient_retried", 0LL) > 0)
      os << "  refine    deformation gradient retried at " << f["gradient_retried"] << " vertices (h_min / 1000), "
         << f["gradient_failed"] << " left out of the normal criterion"
         << (f["gradient_reason"].is_string() ? ": " + f["gradient_reason"].get<std::string>() : std::string()) << "\n";
  }
  if (r.contains("metrics")) os << summarize_metrics(r["metrics"]);
  return os.str();
}

}  // namespace vfsd
