#pragma once
/// \file vdb_export.h
/// The deformed shape and the VFSD velocity field as one OpenVDB file (`vfsd deform --export-vdb`,
/// `vfsd metrics --export-vdb`; docs/design.md "OpenVDB outputs"), for Houdini, Blender and other
/// OpenVDB readers:
///  - "surface": the narrow-band level set of the deformed mesh (FloatGrid, class GRID_LEVEL_SET,
///    negative inside, OpenVDB's meshToLevelSet with a half width of `half_width` voxels; inactive
///    voxels hold ±half_width·h, the inside ones negative).
///  - "velocity_t0", "velocity_t1": v(x, 0) and v(x, 1), the blended field of VFSD whose flow from
///    t = 0 to 1 is the deformation at the exported amount (Vec3SGrid, class GRID_UNKNOWN, vector type
///    VEC_CONTRAVARIANT_RELATIVE, values in world units per unit time t), on every voxel of the
///    support's bounding box (rest ∪ deformed positions of the support vertices) widened by
///    `velocity_padding` voxels. Only for VFSD methods: for the others the file holds the level set
///    alone and says why in the file metadata "vfsd_velocity".
/// All grids share one transform: a linear one of voxel edge h whose voxel (i, j, k) is centred at
/// (i·h, j·h, k·h) in mesh units, h = rest bounding-box diagonal / voxels_per_diagonal by default (the
/// field distortion's grid). The file is written atomically.
/// The writer lives in the OpenVDB translation unit (field_distortion.cpp; without OpenVDB
/// field_distortion_unavailable.cpp refuses); shape_vdb_input() here needs no OpenVDB.

#include <Eigen/Geometry>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "deform/problem.h"
#include "mesh/mesh.h"

namespace vfsd {

struct VdbExportSettings {
  /// Voxel edge h in mesh units; 0 (default) = rest bounding-box diagonal / voxels_per_diagonal.
  double voxel_size = 0.0;
  /// Used when voxel_size = 0. Default 100, as the field distortion (~0.1 s for a 100k-face mesh).
  double voxels_per_diagonal = 100.0;
  /// Narrow-band half width of the level set, in voxels (>= 1). Default 3 (OpenVDB's LEVEL_SET_HALF_WIDTH).
  double half_width = 3.0;
  /// Voxels added on every side of the support's bounding box for the velocity grids (>= 0). Default 2.
  int velocity_padding = 2;
  /// Refuse (InvalidInput) when a velocity grid would hold more voxels than this. Default 5e7.
  double max_voxels = 5e7;

  /// \throw InvalidInput naming the field and value.
  void validate() const;
};

/// What write_shape_vdb writes.
struct VdbExportInput {
  const Positions* rest = nullptr;      ///< for the voxel size (bounding-box diagonal)
  const Positions* deformed = nullptr;  ///< the deformed vertices (#V×3)
  const Faces* faces = nullptr;         ///< their faces; the mesh must be closed for a meaningful sign
  /// v(x, t) in world units per unit t; empty: no velocity grids, `velocity_unavailable` says why.
  /// Must be safe to call from several threads at once.
  std::function<Eigen::Vector3d(const Eigen::Vector3d&, double)> velocity;
  Eigen::AlignedBox3d velocity_box;     ///< the box the velocity grids cover (before padding)
  std::string velocity_unavailable;     ///< the reason when `velocity` is empty
  /// String metadata stored in the file (e.g. {"vfsd_method", "vfsd"}).
  std::vector<std::pair<std::string, std::string>> metadata;
};

/// What write_shape_vdb wrote.
struct VdbExport {
  std::filesystem::path file;
  std::vector<std::string> grids;    ///< grid names in file order
  double voxel_size = 0.0;           ///< h
  long long level_set_voxels = 0;    ///< active voxels of "surface"
  long long velocity_voxels = 0;     ///< voxels of each velocity grid (0 without them)
  std::string velocity_unavailable;  ///< empty when the velocity grids were written
  double level_set_ms = 0.0, velocity_ms = 0.0, write_ms = 0.0;
};

/// True when this build can write .vdb files (has OpenVDB).
bool vdb_export_supported();

/// The input for a deformation: `mesh` is the rest mesh the result indexes (Problem::rest of the
/// deformer's result_problem(), else of the problem), `deformed` its deformed positions, and with
/// `vfsd_method` (a space deformation of the method registry: VFSD's field) the velocity of
/// make_vfsd_field(problem, amount) over the support's box; otherwise velocity_unavailable names
/// `method`. The returned input points into `problem` and `deformed`.
/// \throw InvalidInput for a non-finite amount or mismatched sizes.
VdbExportInput shape_vdb_input(const Problem& problem, const Positions& deformed, double amount,
                               const std::string& method, bool vfsd_method);

/// Writes the grids of the header comment to `path` (atomically; an existing file is replaced).
/// \throw InvalidInput for invalid settings, an open or empty mesh, a grid above max_voxels or a build
///        without OpenVDB (like a backend the build lacks); IoError when the file cannot be written.
VdbExport write_shape_vdb(const std::filesystem::path& path, const VdbExportInput& in,
                          const VdbExportSettings& settings = {});

/// The report block "vdb_export" (docs/design.md "Report (JSON) keys"): file, grids, voxel_size,
/// level_set_voxels, velocity_voxels, velocity_unavailable (null when written) and ms {level_set,
/// velocity, write}.
nlohmann::json vdb_export_json(const VdbExport& out);

/// One line for a command's summary: "  vdb: FILE: surface, velocity_t0, velocity_t1 (h = …, … voxels, … ms)"
/// or, without velocity, "… surface (velocity unavailable: why) …".
std::string describe_vdb_export(const VdbExport& out);

}  // namespace vfsd
