// The "field_distortion" metric: volumetric distortion det F, |FᵀF − I| and σmax/σmin sampled on an
// OpenVDB grid inside the rest shape (field_distortion.h), for the harmonic extension of every
// method's vertex displacements or, on request, a space deformation's own flow (vfsd_space_map.h);
// also the level-set volumes that the volume metric reports.
#include <string>
#include <utility>

#include "mesh/validate.h"
#include "metrics/metric.h"
#include "metrics/vfsd_space_map.h"

namespace vfsd {

namespace fmt = metric_format;

namespace {

nlohmann::json field_json(const FieldDistortion& f) {
  nlohmann::json files = nlohmann::json::array();
  for (const auto& p : f.vdb_files) files.push_back(p.string());
  nlohmann::json j = {{"det_min", f.det_min},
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
    j["poisson_iterations"] = f.poisson_iterations;
    j["poisson_residual"] = f.poisson_residual;
    j["boundary_points"] = f.boundary_points;
    j["boundary_points_approximate"] = f.boundary_points_approximate;
  }
  // Interior (SDF ≤ −h) and band (SDF > −h) statistics; null with a reason for an empty region.
  for (const auto& [key, region] : {std::pair{"interior", &f.interior}, std::pair{"band", &f.band}}) {
    if (!*region) {
      j[key] = nullptr;
      j[std::string(key) + "_null_reason"] = "no evaluated voxel in the region";
      continue;
    }
    const FieldVoxelStats& st = **region;
    j[key] = {{"voxels", st.voxels},
              {"det_min", st.det_min},
              {"det_max", st.det_max},
              {"det_abs_err_mean", st.det_abs_err_mean},
              {"det_nonpositive_fraction", st.det_nonpositive_fraction},
              {"isometric_mean", st.isometric_mean},
              {"conformal_mean", st.conformal_mean},
              {"conformal_p95", st.conformal_p95},
              {"conformal_max", st.conformal_max}};
  }
  return j;
}

void write_levelset_volumes(const FieldDistortion& f, const std::string& reason, nlohmann::json& m) {
  const auto& ls0 = f.levelset_volume_rest;
  const auto& ls1 = f.levelset_volume_deformed;
  m["volume_levelset_rest"] = fmt::optional(ls0);
  m["volume_levelset_deformed"] = fmt::optional(ls1);
  const bool both = ls0 && ls1 && *ls0 != 0.0;
  m["volume_levelset_change_pct"] = both ? nlohmann::json(100.0 * (*ls1 - *ls0) / *ls0) : nlohmann::json(nullptr);
  if (both)
    m.erase("volume_levelset_null_reason");
  else
    m["volume_levelset_null_reason"] = reason.empty() ? std::string("not computed") : reason;
}

void compute_field_distortion(const MetricInput& in, const MetricOptions& o, nlohmann::json& m) {
  m["field_distortion"] = nullptr;
  const MeshReport mr = analyze_mesh(*in.rest);
  if (!mr.closed()) {
    m["field_distortion_null_reason"] = "the rest mesh is not closed (" + std::to_string(mr.boundary_edges) +
                                        " boundary edges, " + std::to_string(mr.non_manifold_edges) +
                                        " non-manifold edges): no interior to voxelise";
    m["volume_levelset_null_reason"] = m["field_distortion_null_reason"];
    return;
  }
  SpaceMap flow;
  const SpaceMap* space_map = nullptr;
  if (o.vfsd_space_map && in.space_deformation && in.problem && in.amount) {
    flow = make_vfsd_space_map(*in.problem, *in.amount);
    space_map = &flow;
  }
  const FieldDistortion f = evaluate_field_distortion(*in.rest, *in.deformed, space_map, o.field);
  if (f.available)
    m["field_distortion"] = field_json(f);
  else
    m["field_distortion_null_reason"] = f.null_reason;
  write_levelset_volumes(f, f.null_reason, m);
}

std::string summarize_field_distortion(const nlohmann::json& m) {
  if (!m.contains("field_distortion") || m["field_distortion"].is_null())
    return "  field           n/a" + fmt::reason(m, "field_distortion_null_reason") + "\n";
  const auto& f = m["field_distortion"];
  return "  field (" + fmt::value(f, "extension") + ", " + fmt::value(f, "gradient") + ")  det F min " +
         fmt::value(f, "det_min") + " max " + fmt::value(f, "det_max") + ", mean |det F - 1| " +
         fmt::value(f, "det_abs_err_mean") + ", det<=0 " + fmt::value(f, "det_nonpositive_fraction") +
         ", |FtF-I| mean " + fmt::value(f, "isometric_mean") + ", conformal p95 " + fmt::value(f, "conformal_p95") +
         "; " + fmt::value(f, "voxels") + " voxels of " + fmt::value(f, "voxel_size") + "\n";
}

}  // namespace

Metric field_distortion_metric() {
  Metric m;
  m.name = "field_distortion";
  m.summary = "volumetric det F, isometric and conformal distortion on an OpenVDB grid (seconds; opt-in)";
  m.default_on = false;
  m.keys = {"field_distortion"};
  m.null_reason_key = "field_distortion_null_reason";
  m.compute = compute_field_distortion;
  m.columns = {{"field_det_min", "field_distortion.det_min"},
               {"field_conformal_p95", "field_distortion.conformal_p95"}};
  m.summarize = summarize_field_distortion;
  return m;
}

}  // namespace vfsd
