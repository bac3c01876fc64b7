#pragma once
/// \file field_distortion.h
/// Volumetric distortion of a deformation measured on an OpenVDB grid (BASELINES.md §2c): the
/// displacement u(X) = φ(X) − X is sampled at voxel centres X covering the interior of the rest shape
/// plus a narrow exterior band, F = I + ∇u by central differences (the sampled region is one voxel
/// wider than the evaluated one: dilate before differencing), and per voxel det F (local volume
/// ratio), ‖FᵀF − I‖_F (isometric distortion) and σmax/σmin of F (conformal distortion).
///
/// Where u comes from (FieldDistortion::extension):
///  - "space_map": a callback φ defined on all of space (VFSD: every voxel centre integrated with the
///    same field and integrator as the vertices, see vfsd_space_map.h). Exact up to the integrator.
///    When the map also gives its Jacobian (VFSD: the variational equation dF/dt = J_v F integrated
///    along the path line), F is that Jacobian per voxel (gradient "variational"); otherwise central
///    differences (gradient "central_differences").
///  - "harmonic": for surface-only methods. Voxels on or outside the rest surface (SDF ≥ 0) get the
///    Dirichlet value φ(X) = P' + R_t (X − P), where t is the closest rest triangle (OpenVDB's
///    polygon index grid), P the closest point on it, P' the same barycentric point on the deformed
///    triangle and R_t the rotation taking t's rest frame (edge, in-plane normal, normal) to its
///    deformed frame (exact for rigid motions). Interior voxels (SDF < 0) solve Δu = 0 with OpenVDB's
///    Poisson solver (PCG, incomplete Cholesky), one solve per component. Identical for every method.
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
  /// Exterior band evaluated outside the rest surface, in voxels (0, 1 or 2). Default 1.
  int exterior_band = 1;
  /// Refuse (null figure with reason) when the bounding box holds more voxels than this. Default 5e7.
  double max_voxels = 5e7;
  /// Harmonic extension: relative residual and iteration cap of the Poisson solve per component.
  double poisson_tolerance = 1e-8;
  int poisson_max_iterations = 2000;
  /// Also compute the OpenVDB level-set volumes of the rest and deformed meshes. Default true.
  bool levelset_volumes = true;
  /// When non-empty, write det_F.vdb, conformal.vdb and isometric.vdb (FloatGrids, world-space
  /// transform) into this folder (created if missing), each atomically.
  std::filesystem::path vdb_dir;

  /// \throw InvalidInput naming the field and value.
  void validate() const;
};

struct FieldDistortion {
  bool available = false;
  std::string null_reason;          ///< why not available
  std::string extension;            ///< "space_map" or "harmonic"
  std::string gradient;             ///< how F was obtained: "variational" (SpaceMap::with_jacobian) or "central_differences"
  double voxel_size = 0.0;          ///< h used
  long long voxels = 0;             ///< voxels evaluated (interior + exterior band)
  long long failed_voxels = 0;      ///< space_map: voxel centres (or stencil neighbours) it could not map
  double det_min = 0.0, det_max = 0.0;
  double det_abs_err_mean = 0.0;    ///< mean |det F − 1|
  double det_nonpositive_fraction = 0.0;  ///< fraction of voxels with det F ≤ 0 (inversions)
  double isometric_mean = 0.0;      ///< mean ‖FᵀF − I‖_F
  double conformal_mean = 1.0;      ///< mean σmax/σmin
  double conformal_p95 = 1.0;       ///< 95th percentile of σmax/σmin
  int poisson_iterations = 0;       ///< harmonic: most PCG iterations of the three solves
  double poisson_residual = 0.0;    ///< harmonic: largest final relative residual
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
