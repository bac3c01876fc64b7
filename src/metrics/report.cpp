#include "metrics/report.h"

#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "core/errors.h"
#include "core/timer.h"
#include "mesh/validate.h"
#include "metrics/region_checks.h"

namespace vfsd {

using nlohmann::json;

void MetricsSettings::validate() const {
  intersections.validate();
  field.validate();
}

MetricsReport evaluate_metrics(const Mesh& rest, const Positions& deformed, const Regions* regions,
                               const MetricsSettings& settings, const SpaceMap* space_map) {
  settings.validate();
  validate_mesh(rest, "metrics: rest mesh");
  VFSD_CHECK(deformed.rows() == rest.V.rows(), "metrics: the deformed mesh has ", deformed.rows(),
             " vertices, the rest mesh ", rest.V.rows(), " (both must list the same vertices in the same order)");
  for (Eigen::Index i = 0; i < deformed.rows(); ++i)
    VFSD_CHECK(deformed.row(i).allFinite(), "metrics: deformed vertex ", i, " is not finite (", deformed(i, 0), ", ",
               deformed(i, 1), ", ", deformed(i, 2), ")");
  VFSD_CHECK(!regions || static_cast<Eigen::Index>(regions->labels.size()) == rest.V.rows(), "metrics: ",
             regions ? regions->labels.size() : 0, " region labels for ", rest.V.rows(), " vertices");

  MetricsReport r;
  r.vertices = rest.num_vertices();
  r.faces = rest.num_faces();
  r.bbox_diagonal = bounding_box_diagonal(rest.V);
  Stopwatch watch;

  if (settings.volume) {
    r.volume = evaluate_volume(rest, deformed);
    r.timing_ms["volume"] = watch.elapsed_ms();
  } else {
    r.volume.null_reason = "disabled";
  }

  if (settings.self_intersections) {
    watch.restart();
    r.self_intersections = evaluate_self_intersections(rest, deformed, settings.intersections);
    r.timing_ms["self_intersections"] = watch.elapsed_ms();
  }

  std::vector<unsigned char> support_face;
  if (!regions) {
    r.regions_null_reason = "no regions (give a scenario)";
  } else {
    std::vector<int> rigid, fixed;
    for (int v = 0; v < rest.num_vertices(); ++v) {
      const Region l = regions->labels[v];
      if (l == Region::Handle || l == Region::InnerBand) rigid.push_back(v);
      if (l == Region::OuterBand || l == Region::Fixed) fixed.push_back(v);
    }
    const double diag = r.bbox_diagonal > 0.0 ? r.bbox_diagonal : 1.0;
    if (!rigid.empty()) r.handle_rigidity_error = rigidity_error(rest.V, deformed, rigid, diag);
    if (!fixed.empty()) r.fixed_max_displacement = max_displacement(rest.V, deformed, fixed, diag);
    if (rigid.empty() || fixed.empty())
      r.regions_null_reason = rigid.empty() ? "the handle and inner band are empty" : "the outer band and fixed part are empty";
    support_face.assign(static_cast<std::size_t>(rest.num_faces()), 0);
    for (int f = 0; f < rest.num_faces(); ++f)
      for (int k = 0; k < 3; ++k) support_face[f] |= regions->labels[rest.F(f, k)] == Region::Support;
  }

  if (settings.surface_distortion) {
    watch.restart();
    r.surface = evaluate_surface_distortion(rest, deformed, regions ? &support_face : nullptr);
    r.timing_ms["surface_distortion"] = watch.elapsed_ms();
  }

  if (!settings.field_distortion) {
    r.field_null_reason = "disabled";
  } else {
    const MeshReport mr = analyze_mesh(rest);
    if (!mr.closed()) {
      r.field_null_reason = "the rest mesh is not closed (" + std::to_string(mr.boundary_edges) + " boundary edges, " +
                            std::to_string(mr.non_manifold_edges) + " non-manifold edges): no interior to voxelise";
    } else {
      watch.restart();
      FieldDistortionSettings fs = settings.field;
      fs.levelset_volumes = fs.levelset_volumes && settings.volume;
      r.field = evaluate_field_distortion(rest, deformed, space_map, fs);
      if (!r.field->available) r.field_null_reason = r.field->null_reason;
      r.timing_ms["field_distortion"] = watch.elapsed_ms();
    }
  }
  double total = 0.0;
  for (const auto& [k, v] : r.timing_ms.items()) total += v.get<double>();
  r.timing_ms["total"] = total;
  return r;
}

namespace {

json opt(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

json stats_json(const DistortionStats& s) {
  if (s.faces == 0) return nullptr;
  return {{"area_log_mean", s.area_log_mean}, {"area_log_max", s.area_log_max}, {"conformal_mean", s.conformal_mean},
          {"conformal_p95", s.conformal_p95}, {"conformal_max", s.conformal_max}, {"faces", s.faces}};
}

}  // namespace

json metrics_to_json(const MetricsReport& r) {
  json m;
  m["volume_rest"] = opt(r.volume.rest);
  m["volume_deformed"] = opt(r.volume.deformed);
  m["volume_change_pct"] = opt(r.volume.change_pct);
  if (!r.volume.null_reason.empty()) m["volume_null_reason"] = r.volume.null_reason;

  std::optional<double> ls0, ls1;
  if (r.field) {
    ls0 = r.field->levelset_volume_rest;
    ls1 = r.field->levelset_volume_deformed;
  }
  m["volume_levelset_rest"] = opt(ls0);
  m["volume_levelset_deformed"] = opt(ls1);
  m["volume_levelset_change_pct"] = ls0 && ls1 && *ls0 != 0.0 ? json(100.0 * (*ls1 - *ls0) / *ls0) : json(nullptr);
  if (!ls0 || !ls1)
    m["volume_levelset_null_reason"] = !r.field_null_reason.empty() ? r.field_null_reason : std::string("not computed");

  const char* si_keys[] = {"self_intersections_rest", "self_intersections_deformed", "self_intersections_new",
                           "self_intersections_rest_strict", "self_intersections_deformed_strict",
                           "self_intersections_new_strict", "degenerate_faces_rest", "degenerate_faces_deformed"};
  if (r.self_intersections && r.self_intersections->available) {
    const auto& s = *r.self_intersections;
    const long long vals[] = {s.rest_pairs,  s.deformed_pairs,  s.new_pairs,       s.rest_strict,
                              s.deformed_strict, s.new_strict, s.rest_degenerate, s.deformed_degenerate};
    for (int k = 0; k < 8; ++k) m[si_keys[k]] = vals[k];
    m["self_intersections_capped"] = s.capped;
  } else {
    for (const char* k : si_keys) m[k] = nullptr;
    m["self_intersections_capped"] = nullptr;
    m["self_intersections_null_reason"] = r.self_intersections ? r.self_intersections->null_reason : std::string("disabled");
  }

  if (r.surface) {
    const auto& s = *r.surface;
    m["flipped_faces"] = s.flipped_faces;
    m["flipped_faces_vs_rest"] = s.flipped_faces_vs_rest;
    json sd = stats_json(s.all);
    if (!sd.is_null()) {
      sd["collapsed_faces"] = s.collapsed_faces;
      sd["degenerate_rest_faces"] = s.degenerate_rest_faces;
      sd["support"] = stats_json(s.support);
    }
    m["surface_distortion"] = sd;
    if (sd.is_null()) m["surface_distortion_null_reason"] = "no non-degenerate face";
  } else {
    m["flipped_faces"] = nullptr;
    m["flipped_faces_vs_rest"] = nullptr;
    m["surface_distortion"] = nullptr;
    m["surface_distortion_null_reason"] = "disabled";
  }

  m["handle_rigidity_error"] = opt(r.handle_rigidity_error);
  m["fixed_max_displacement"] = opt(r.fixed_max_displacement);
  if (!r.regions_null_reason.empty()) m["regions_null_reason"] = r.regions_null_reason;

  if (r.field && r.field->available) {
    const auto& f = *r.field;
    json files = json::array();
    for (const auto& p : f.vdb_files) files.push_back(p.string());
    m["field_distortion"] = {{"det_min", f.det_min},
                             {"det_max", f.det_max},
                             {"det_abs_err_mean", f.det_abs_err_mean},
                             {"det_nonpositive_fraction", f.det_nonpositive_fraction},
                             {"isometric_mean", f.isometric_mean},
                             {"conformal_mean", f.conformal_mean},
                             {"conformal_p95", f.conformal_p95},
                             {"voxels", f.voxels},
                             {"voxel_size", f.voxel_size},
                             {"extension", f.extension},
                             {"gradient", f.gradient},
                             {"failed_voxels", f.failed_voxels},
                             {"vdb_files", files}};
    if (f.extension == "harmonic") {
      m["field_distortion"]["poisson_iterations"] = f.poisson_iterations;
      m["field_distortion"]["poisson_residual"] = f.poisson_residual;
      m["field_distortion"]["boundary_points"] = f.boundary_points;
      m["field_distortion"]["boundary_points_approximate"] = f.boundary_points_approximate;
    }
    // Interior (SDF ≤ −h) and band (SDF > −h) statistics; null with a reason for an empty region.
    for (const auto& [key, region] : {std::pair{"interior", &f.interior}, std::pair{"band", &f.band}}) {
      auto& slot = m["field_distortion"][key];
      if (!*region) {
        slot = nullptr;
        m["field_distortion"][std::string(key) + "_null_reason"] = "no evaluated voxel in the region";
        continue;
      }
      const FieldVoxelStats& st = **region;
      slot = {{"voxels", st.voxels},
              {"det_min", st.det_min},
              {"det_max", st.det_max},
              {"det_abs_err_mean", st.det_abs_err_mean},
              {"det_nonpositive_fraction", st.det_nonpositive_fraction},
              {"isometric_mean", st.isometric_mean},
              {"conformal_mean", st.conformal_mean},
              {"conformal_p95", st.conformal_p95},
              {"conformal_max", st.conformal_max}};
    }
  } else {
    m["field_distortion"] = nullptr;
    m["field_distortion_null_reason"] = r.field_null_reason;
  }
  m["timing_ms"] = r.timing_ms;
  return m;
}

namespace {

std::string num(const json& v, int precision = 4) {
  if (v.is_null()) return "n/a";
  std::ostringstream os;
  os.precision(precision);
  if (v.is_number_integer())
    os << v.get<long long>();
  else if (v.is_number())
    os << v.get<double>();
  else
    os << v.dump();
  return os.str();
}

std::string val(const json& m, const char* key, int precision = 4) { return m.contains(key) ? num(m[key], precision) : "n/a"; }

}  // namespace

std::string summarize_metrics(const json& m) {
  std::ostringstream os;
  os << "  volume          rest " << val(m, "volume_rest", 7) << ", deformed " << val(m, "volume_deformed", 7)
     << ", change " << val(m, "volume_change_pct") << " %";
  if (m.contains("volume_null_reason")) os << "  (" << m["volume_null_reason"].get<std::string>() << ")";
  os << "\n  level-set vol.  rest " << val(m, "volume_levelset_rest", 7) << ", deformed "
     << val(m, "volume_levelset_deformed", 7) << ", change " << val(m, "volume_levelset_change_pct") << " %\n";
  os << "  intersections   rest " << val(m, "self_intersections_rest") << " (strict "
     << val(m, "self_intersections_rest_strict") << "), deformed " << val(m, "self_intersections_deformed")
     << " (strict " << val(m, "self_intersections_deformed_strict") << "), new " << val(m, "self_intersections_new")
     << " (strict " << val(m, "self_intersections_new_strict") << ")";
  if (m.contains("self_intersections_null_reason")) os << "  (" << m["self_intersections_null_reason"].get<std::string>() << ")";
  os << "\n  flipped faces   " << val(m, "flipped_faces") << " (vs unaligned rest normals: " << val(m, "flipped_faces_vs_rest")
     << ")\n";
  os << "  regions         handle rigidity error " << val(m, "handle_rigidity_error") << ", fixed max displacement "
     << val(m, "fixed_max_displacement") << " (x bbox diagonal)";
  if (m.contains("regions_null_reason")) os << "  (" << m["regions_null_reason"].get<std::string>() << ")";
  os << "\n";
  if (!m["surface_distortion"].is_null()) {
    const auto& s = m["surface_distortion"];
    os << "  surface         |ln area| mean " << val(s, "area_log_mean") << " max " << val(s, "area_log_max")
       << ", conformal mean " << val(s, "conformal_mean") << " p95 " << val(s, "conformal_p95") << " max "
       << val(s, "conformal_max") << "\n";
    if (s.contains("support") && !s["support"].is_null()) {
      const auto& p = s["support"];
      os << "    support       |ln area| mean " << val(p, "area_log_mean") << " max " << val(p, "area_log_max")
         << ", conformal mean " << val(p, "conformal_mean") << " p95 " << val(p, "conformal_p95") << " max "
         << val(p, "conformal_max") << " (" << val(p, "faces") << " faces)\n";
    }
  } else {
    os << "  surface         n/a\n";
  }
  if (!m["field_distortion"].is_null()) {
    const auto& f = m["field_distortion"];
    os << "  field (" << f["extension"].get<std::string>()
       << (f.contains("gradient") ? ", " + f["gradient"].get<std::string>() : std::string()) << ")  det F min " << val(f, "det_min") << " max "
       << val(f, "det_max") << ", mean |det F - 1| " << val(f, "det_abs_err_mean") << ", det<=0 "
       << val(f, "det_nonpositive_fraction") << ", |FtF-I| mean " << val(f, "isometric_mean")
       << ", conformal p95 " << val(f, "conformal_p95") << "; " << val(f, "voxels") << " voxels of "
       << val(f, "voxel_size") << "\n";
  } else {
    os << "  field           n/a: " << m.value("field_distortion_null_reason", std::string("?")) << "\n";
  }
  if (m.contains("timing_ms")) os << "  time            " << m["timing_ms"].dump() << " ms\n";
  return os.str();
}

}  // namespace vfsd
