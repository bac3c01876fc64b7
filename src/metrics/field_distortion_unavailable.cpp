// Built instead of field_distortion.cpp when OpenVDB is not found: every figure is null with a reason.
#include "metrics/field_distortion.h"

#include <cmath>

#include "core/errors.h"
#include "metrics/vdb_export.h"

namespace vfsd {

void FieldDistortionSettings::validate() const {
  VFSD_CHECK(std::isfinite(voxel_size) && voxel_size >= 0.0,
             "FieldDistortionSettings: voxel_size must be >= 0 (0 = automatic), got ", voxel_size);
  VFSD_CHECK(std::isfinite(voxels_per_diagonal) && voxels_per_diagonal >= 4.0,
             "FieldDistortionSettings: voxels_per_diagonal must be >= 4, got ", voxels_per_diagonal);
  VFSD_CHECK(exterior_band >= 0 && exterior_band <= 2, "FieldDistortionSettings: exterior_band must be 0, 1 or 2, got ",
             exterior_band);
}

bool field_distortion_supported() { return false; }

double field_voxel_size(const Positions& rest, const FieldDistortionSettings& s) {
  return s.voxel_size > 0.0 ? s.voxel_size : bounding_box_diagonal(rest) / s.voxels_per_diagonal;
}

std::optional<double> levelset_volume(const Positions&, const Faces&, double) { return std::nullopt; }

FieldDistortion evaluate_field_distortion(const Mesh& rest, const Positions&, const SpaceMap* space_map,
                                          const FieldDistortionSettings& settings) {
  settings.validate();
  FieldDistortion out;
  out.extension = space_map ? "space_map" : "harmonic";
  out.voxel_size = field_voxel_size(rest.V, settings);
  out.null_reason = "this build has no OpenVDB (field distortion and level-set volumes unavailable)";
  return out;
}

bool vdb_export_supported() { return false; }

VdbExport write_shape_vdb(const std::filesystem::path& path, const VdbExportInput&, const VdbExportSettings& settings) {
  settings.validate();
  VFSD_THROW(InvalidInput, path.string(), ": this build has no OpenVDB (no .vdb output)");
}

}  // namespace vfsd
