#pragma once
/// \file field_distortion.h
/// Volumetric distortion of a deformation measured on an OpenVDB grid (docs/baselines.md §2(c)): the
/// displacement u(X) = φ(X) − X is sampled at voxel centres X, F = I + ∇u per voxel, and per voxel
/// det F (local volume ratio), ‖FᵀF − I‖_F (isometric distortion) and σmax/σmin of F (conformal
/// distortion, singular_values.h). Statistics are reported over all evaluated voxels and separately
/// for the interior (SDF ≤ −h: farther than one voxel edge inside the rest surface) and the band
/// (SDF > −h: within one voxel edge of the surface, inside or outside).
///
/// Where u comes from (FieldDistortion::extension):
///  - "space_map": a callback φ defined on all of space (VFSD: every voxel centre integrated with the
///    same field and integrator as the vertices, see vfsd_space_map.h), sampled on the interior plus
///    an exterior band. Exact up to the integrator. When the map also gives its Jacobian (VFSD: the
///    variational equation dF/dt = J_v F integrated along the path line), F is that Jacobian per voxel
///    (gradient "variational"); otherwise central differences (gradient "central_differences"; the
///    sampled region is one voxel wider than the evaluated one).
///  - "harmonic": for surface-only methods, u is known on the rest surface only (barycentric
///    interpolation of the vertex displacements, exact for any affine map) and extended harmonically
///    into the voxels inside it (SDF < 0). Boundary points: where the grid line from an inside voxel
///    centre to an axis neighbour outside the surface crosses a rest triangle (exact intersection), at
///    fraction θ ∈ [min_boundary_fraction, 1] of the voxel edge. Δu = 0 with the 7-point Laplacian and
///    the symmetric second-order Dirichlet treatment of Gibou et al. (2002) at the boundary points
///    (OpenVDB's Poisson solver, PCG with incomplete Cholesky, one solve per component); F from the
///    second-order three-point derivative through the neighbours or boundary points on each axis
///    (central differences away from the surface; gradient "boundary_points"). Both steps are exact
///    for affine u, and the least-squares affine fit of the vertex displacements is split off before
///    the solve (the extension is linear in its data), so a linear map or a rigid motion comes out
///    exact to rounding in the interior and in the band, whatever the Poisson tolerance. Only voxels
///    inside the rest surface are evaluated (exterior_band applies to the space map). Identical for
///    every method.
/// The OpenVDB code is one translation unit; without OpenVDB every result is unavailable with a reason.

#include <Eigen/Core>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "mesh/mesh.h"

namespace vfsd {

/// φ: rest space → deformed space, optionally with its Jacobian ∂φ/∂X. Both callbacks must be safe
/// to call from several threads at once; they may throw SolverFailure for a point they cannot map
/// (the voxel is then skipped and counted).
struct SpaceMap {
  using Map = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;
  /// Returns φ(X) and writes ∂φ/∂X into the second argument.
  using MapWithJacobian = std::function<Eigen::Vector3d(const Eigen::Vector3d&, Eigen::Matrix3d&)>;

  SpaceMap() = default;
  /// A map without Jacobian (any callable X ↦ φ(X)): F then comes from central differences of φ.
  template <class Fn, class = std::enable_if_t<!std::is_same_v<std::decay_t<Fn>, SpaceMap> &&
                                               std::is_invocable_r_v<Eigen::Vector3d, const Fn&, const Eigen::Vector3d&>>>
  SpaceMap(Fn fn) : map(std::move(fn)) {}  // NOLINT(google-explicit-constructor): lambdas convert
  SpaceMap(Map m, MapWithJacobian j) : map(std::move(m)), with_jacobian(std::move(j)) {}

  Eigen::Vector3d operator()(const Eigen::Vector3d& x) const { return map(x); }

  Map map;
  /// Optional. When set, field distortion takes F from it per voxel ("variational": exact up to the
  /// map's integrator, no differencing error and no stencil) instead of central differences of `map`.
  MapWithJacobian with_jacobian;
};

struct FieldDistortionSettings {
  /// Voxel edge h in mesh units; 0 (default) = rest bounding-box diagonal / voxels_per_diagonal.
  double voxel_size = 0.0;
  /// Used when voxel_size = 0. Default 100: ~1e5 voxels for the 4×1×1 cylinder, ~0.1–1 s per report.
  double voxels_per_diagonal = 100.0;
  /// Space map only: exterior band evaluated outside the rest surface, in voxels (0, 1 or 2). Default 1.
  int exterior_band = 1;
  /// Refuse (null figure with reason) when the bounding box holds more voxels than this. Default 5e7.
  double max_voxels = 5e7;
  /// Harmonic extension: relative residual and iteration cap of the Poisson solve per component.
  double poisson_tolerance = 1e-8;
  int poisson_max_iterations = 2000;
  /// Harmonic extension: a boundary point closer to the voxel centre than this fraction of the voxel
  /// edge is moved out to it (the stencil weight is 1/θ; without a floor a surface through a voxel
  /// centre makes it unbounded). The value moves with the affine fit, so an affine map stays exact;
  /// otherwise it shifts by at most this·h·|∇(u − affine fit)|. Default 1e-3 (in [1e-6, 0.5]).
  double min_boundary_fraction = 1e-3;
  /// Also compute the OpenVDB level-set volumes of the rest and deformed meshes. Default true.
  bool levelset_volumes = true;
  /// When non-empty, write det_F.vdb, conformal.vdb and isometric.vdb (FloatGrids, world-space
  /// transform) into this folder (created if missing), each atomically.
  std::filesystem::path vdb_dir;

  /// \throw InvalidInput naming the field and value.
  void validate() const;
};

/// Per-voxel statistics over a set of evaluated voxels.
struct FieldVoxelStats {
  long long voxels = 0;
  double det_min = 0.0, det_max = 0.0;
  double det_abs_err_mean = 0.0;          ///< mean |det F − 1|
  double det_nonpositive_fraction = 0.0;  ///< fraction with det F ≤ 0 (inversions)
  double isometric_mean = 0.0;            ///< mean ‖FᵀF − I‖_F
  double conformal_mean = 1.0;            ///< mean σmax/σmin
  double conformal_p95 = 1.0;             ///< 95th percentile (vfsd::percentile, type 7) of σmax/σmin
  double conformal_max = 1.0;             ///< max σmax/σmin (kConformalCap for a collapsed voxel)
};

struct FieldDistortion {
  bool available = false;
  std::string null_reason;          ///< why not available
  std::string extension;            ///< "space_map" or "harmonic"
  /// How F was obtained: "variational" (SpaceMap::with_jacobian), "central_differences" (space map) or
  /// "boundary_points" (harmonic: three-point derivatives through neighbours and boundary points).
  std::string gradient;
  double voxel_size = 0.0;          ///< h used
  long long voxels = 0;             ///< voxels evaluated (space map: interior + exterior band; harmonic: inside)
  long long failed_voxels = 0;      ///< space_map: voxel centres (or stencil neighbours) it could not map
  double det_min = 0.0, det_max = 0.0;
  double det_abs_err_mean = 0.0;    ///< mean |det F − 1|
  double det_nonpositive_fraction = 0.0;  ///< fraction of voxels with det F ≤ 0 (inversions)
  double isometric_mean = 0.0;      ///< mean ‖FᵀF − I‖_F
  double conformal_mean = 1.0;      ///< mean σmax/σmin
  double conformal_p95 = 1.0;       ///< 95th percentile (vfsd::percentile, type 7) of σmax/σmin
  /// The same statistics over the interior (SDF ≤ −h) and the band (SDF > −h) voxels; nullopt when
  /// the region holds no evaluated voxel (a shape thinner than two voxels has no interior).
  std::optional<FieldVoxelStats> interior, band;
  int poisson_iterations = 0;       ///< harmonic: most PCG iterations of the three solves
  double poisson_residual = 0.0;    ///< harmonic: largest final relative residual
  long long boundary_points = 0;    ///< harmonic: grid-line crossings with the rest surface used as Dirichlet data
  /// Harmonic: boundary points where the exact intersection was not found (the SDF sign and the
  /// triangles disagree within float rounding), taken at the SDF's zero instead. 0 in practice.
  long long boundary_points_approximate = 0;
  std::optional<double> levelset_volume_rest;      ///< OpenVDB levelSetVolume of the rest mesh
  std::optional<double> levelset_volume_deformed;  ///< same for the deformed positions
  std::vector<std::filesystem::path> vdb_files;    ///< files written (vdb_dir)
};

/// True when this build has OpenVDB (otherwise evaluate_field_distortion always reports unavailable).
bool field_distortion_supported();

/// The voxel size the settings give for a rest mesh.
double field_voxel_size(const Positions& rest, const FieldDistortionSettings& settings);

/// Evaluates the field distortion. Unavailable (with a reason, never a wrong number) when OpenVDB is
/// missing, the voxel count would exceed max_voxels, or the rest mesh yields no interior voxel.
/// \param rest a closed rest mesh (the caller checks closedness; the SDF needs it).
/// \param deformed #V×3 deformed positions (used by the harmonic extension and the level-set volume).
/// \param space_map optional φ; nullptr selects the harmonic extension.
/// \throw InvalidInput for invalid settings or mismatched sizes; IoError when a .vdb cannot be written.
FieldDistortion evaluate_field_distortion(const Mesh& rest, const Positions& deformed, const SpaceMap* space_map,
                                          const FieldDistortionSettings& settings = {});

/// OpenVDB levelSetVolume of the narrow-band level set (half width 3 voxels) of (V, F) at voxel size h.
/// nullopt without OpenVDB. \pre closed mesh, h > 0.
std::optional<double> levelset_volume(const Positions& V, const Faces& F, double h);

}  // namespace vfsd
