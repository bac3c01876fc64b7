#pragma once
/// \file report.h
/// All metrics of one rest/deformed pair (DESIGN.md "Report (JSON) keys", block `metrics`): volume,
/// self-intersections, region checks, surface and field distortion. Figures that are not meaningful
/// for the input are null with a `*_null_reason`, never a wrong number.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "deform/regions.h"
#include "mesh/mesh.h"
#include "metrics/field_distortion.h"
#include "metrics/self_intersections.h"
#include "metrics/surface_distortion.h"
#include "metrics/volume.h"

namespace vfsd {

struct MetricsSettings {
  bool volume = true;              ///< CGAL volume (and, with field, OpenVDB level-set volumes). Default on.
  bool self_intersections = true;  ///< CGAL self-intersection pairs. Default on.
  bool surface_distortion = true;  ///< per-triangle distortion and flipped faces. Default on.
  bool field_distortion = true;    ///< OpenVDB field distortion. Default on.
  SelfIntersectionSettings intersections;  ///< defaults: max_pairs 1e6, keep_pairs false
  /// Defaults: voxel size = rest bbox diagonal / 100, exterior band 1 voxel, level-set volumes on.
  FieldDistortionSettings field;
  /// \throw InvalidInput naming the field (delegates to the nested settings).
  void validate() const;
};

struct MetricsReport {
  int vertices = 0, faces = 0;
  VolumeMetrics volume;                    ///< null figures with reason for open/inside-out rest meshes
  std::optional<SelfIntersectionMetrics> self_intersections;  ///< empty when disabled
  std::optional<double> handle_rigidity_error;   ///< H ∪ I, relative to the rest bbox diagonal
  std::optional<double> fixed_max_displacement;  ///< O ∪ Fx, relative to the rest bbox diagonal
  std::string regions_null_reason;               ///< why the two above are null
  std::optional<SurfaceDistortion> surface;      ///< empty when disabled
  std::optional<FieldDistortion> field;          ///< empty when disabled or the rest mesh is not closed
  std::string field_null_reason;                 ///< why `field` is empty or unavailable
  double bbox_diagonal = 0.0;                    ///< of the rest mesh
  nlohmann::json timing_ms = nlohmann::json::object();  ///< per metric, milliseconds
};

/// Evaluates every enabled metric.
/// \param rest the rest mesh (validated here).
/// \param deformed #V×3 deformed positions in the rest vertex order, over rest.F.
/// \param regions optional labels of the rest mesh (nullptr: region checks and support statistics are null).
/// \param space_map optional space deformation φ for the field distortion (VFSD; see vfsd_space_map.h);
///        nullptr selects the harmonic extension of the vertex displacements.
/// \throw InvalidInput (message names the values) for an empty or invalid rest mesh, a vertex count
///        mismatch, a non-finite deformed position (names the vertex), regions of another size, or
///        invalid settings; IoError when settings.field.vdb_dir cannot be written.
MetricsReport evaluate_metrics(const Mesh& rest, const Positions& deformed, const Regions* regions,
                               const MetricsSettings& settings, const SpaceMap* space_map = nullptr);

/// The DESIGN.md keys (volume_rest, volume_deformed, volume_change_pct, self_intersections_rest,
/// self_intersections_deformed, self_intersections_new, flipped_faces, handle_rigidity_error,
/// fixed_max_displacement, surface_distortion{...}, field_distortion{...}) plus: volume_levelset_rest,
/// volume_levelset_deformed, volume_levelset_change_pct, self_intersections_{rest,deformed,new}_strict,
/// self_intersections_capped, degenerate_faces_{rest,deformed}, flipped_faces_vs_rest,
/// surface_distortion.{faces, collapsed_faces, degenerate_rest_faces, support{...}},
/// field_distortion.{conformal_mean, det_nonpositive_fraction, voxel_size, extension, gradient, failed_voxels,
/// poisson_iterations, poisson_residual, vdb_files}, timing_ms; and a `<key>_null_reason` string for
/// every null figure.
nlohmann::json metrics_to_json(const MetricsReport& report);

/// A readable multi-line summary of metrics_to_json output.
std::string summarize_metrics(const nlohmann::json& metrics);

}  // namespace vfsd
