// The OpenVDB-free half of metrics/vdb_export.h: settings and the input for a deformation. The writer
// is in the OpenVDB translation unit (field_distortion.cpp), so this file compiles without OpenVDB.
#include "metrics/vdb_export.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "core/errors.h"
#include "deform/problem_field.h"

namespace vfsd {

void VdbExportSettings::validate() const {
  VFSD_CHECK(std::isfinite(voxel_size) && voxel_size >= 0.0,
             "VdbExportSettings: voxel_size must be >= 0 (0 = automatic), got ", voxel_size);
  VFSD_CHECK(std::isfinite(voxels_per_diagonal) && voxels_per_diagonal >= 4.0,
             "VdbExportSettings: voxels_per_diagonal must be >= 4, got ", voxels_per_diagonal);
  VFSD_CHECK(std::isfinite(half_width) && half_width >= 1.0, "VdbExportSettings: half_width must be >= 1 voxel, got ",
             half_width);
  VFSD_CHECK(velocity_padding >= 0, "VdbExportSettings: velocity_padding must be >= 0, got ", velocity_padding);
  VFSD_CHECK(max_voxels >= 1.0, "VdbExportSettings: max_voxels must be >= 1, got ", max_voxels);
}

VdbExportInput shape_vdb_input(const Problem& problem, const Positions& deformed, double amount,
                               const std::string& method, bool vfsd_method) {
  VFSD_CHECK(std::isfinite(amount), "shape_vdb_input: amount must be finite, got ", amount);
  VFSD_CHECK(deformed.rows() == problem.rest.V.rows() && deformed.cols() == 3, "shape_vdb_input: ", deformed.rows(),
             " deformed positions for ", problem.rest.V.rows(), " rest vertices");
  VdbExportInput in;
  in.rest = &problem.rest.V;
  in.deformed = &deformed;
  in.faces = &problem.rest.F;
  in.metadata = {{"vfsd_method", method}, {"vfsd_amount", detail::concat(amount)}, {"vfsd_scenario", problem.name}};
  if (!vfsd_method) {
    in.velocity_unavailable = "method '" + method + "' is no VFSD method: it has no velocity field";
    return in;
  }
  // The support's box at rest and deformed: v(·, 0) lives around the rest support, v(·, 1) around the
  // deformed one. A problem without support vertices gets the whole mesh's box.
  std::vector<int> support = problem.regions.vertices(Region::Support);
  if (support.empty())
    for (int v = 0; v < problem.rest.V.rows(); ++v) support.push_back(v);
  for (int v : support) {
    in.velocity_box.extend(Eigen::Vector3d(problem.rest.V.row(v).transpose()));
    in.velocity_box.extend(Eigen::Vector3d(deformed.row(v).transpose()));
  }
  if (problem.motion.scaled(amount).is_identity()) {  // no motion, no flow: v ≡ 0
    in.velocity = [](const Eigen::Vector3d&, double) { return Eigen::Vector3d::Zero().eval(); };
    return in;
  }
  auto field = std::make_shared<const DeformationField>(make_vfsd_field(problem, amount));
  in.velocity = [field](const Eigen::Vector3d& x, double t) { return field->velocity(x, t); };
  return in;
}

nlohmann::json vdb_export_json(const VdbExport& out) {
  return {{"file", out.file.string()},
          {"grids", out.grids},
          {"voxel_size", out.voxel_size},
          {"level_set_voxels", out.level_set_voxels},
          {"velocity_voxels", out.velocity_voxels},
          {"velocity_unavailable",
           out.velocity_unavailable.empty() ? nlohmann::json(nullptr) : nlohmann::json(out.velocity_unavailable)},
          {"ms", {{"level_set", out.level_set_ms}, {"velocity", out.velocity_ms}, {"write", out.write_ms}}}};
}

std::string describe_vdb_export(const VdbExport& out) {
  std::string grids;
  for (const auto& g : out.grids) grids += (grids.empty() ? "" : ", ") + g;
  char level[128], velocity[128] = "", write[64];
  std::snprintf(level, sizeof level, " (h = %.4g; level set %lld voxels, %.0f ms", out.voxel_size,
                out.level_set_voxels, out.level_set_ms);
  if (out.velocity_unavailable.empty())
    std::snprintf(velocity, sizeof velocity, "; velocity %lld voxels per grid, %.0f ms", out.velocity_voxels,
                  out.velocity_ms);
  std::snprintf(write, sizeof write, "; write %.0f ms)", out.write_ms);
  std::string line = "  vdb: " + out.file.string() + ": " + grids;
  if (!out.velocity_unavailable.empty()) line += " (no velocity grids: " + out.velocity_unavailable + ")";
  return line + level + velocity + write + "\n";
}

}  // namespace vfsd
