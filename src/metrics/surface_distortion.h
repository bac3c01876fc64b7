#pragma once
/// \file surface_distortion.h
/// Exact per-triangle distortion (no voxels): the 3×2 deformation gradient of each triangle, its
/// singular values σ₁ ≥ σ₂, the area ratio σ₁σ₂ and the conformal ratio σ₁/σ₂; and fold-overs.

#include <Eigen/Core>
#include <vector>

#include "mesh/mesh.h"
#include "metrics/singular_values.h"

namespace vfsd {

/// Singular values of one triangle's deformation gradient (rest triangle → deformed triangle).
/// sigma2 = 0 for a deformed triangle that collapsed. \pre the rest triangle is not degenerate.
Eigen::Vector2d triangle_singular_values(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                         const Eigen::Vector3d& A, const Eigen::Vector3d& B, const Eigen::Vector3d& C);

/// Statistics over a set of faces, weighted by rest area (percentiles are area-weighted too).
struct DistortionStats {
  int faces = 0;                 ///< faces included (degenerate rest faces are skipped)
  double area_log_mean = 0.0;    ///< area-weighted mean of |ln(A'/A)| (0 = area preserved)
  double area_log_max = 0.0;     ///< max |ln(A'/A)|
  double conformal_mean = 1.0;   ///< area-weighted mean of σ₁/σ₂ (1 = conformal)
  double conformal_p95 = 1.0;    ///< area-weighted 95th percentile of σ₁/σ₂
  double conformal_max = 1.0;    ///< max σ₁/σ₂, capped at kConformalCap for collapsed triangles
};

struct SurfaceDistortion {
  DistortionStats all;           ///< every non-degenerate face
  DistortionStats support;       ///< faces with at least one support vertex (empty without regions)
  int degenerate_rest_faces = 0; ///< rest area ≤ 1e-14·diag², skipped
  int collapsed_faces = 0;       ///< deformed σ₂ ≤ σ₁/kConformalCap (is_collapsed; conformal ratio capped)
  int flipped_faces = 0;         ///< normal turned > 90° against the locally rigidly aligned rest normal
  int flipped_faces_vs_rest = 0; ///< normal turned > 90° against the unaligned rest normal
  std::vector<int> flipped_face_list;  ///< the faces counted by flipped_faces, ascending
};

/// Per-face distortion and fold-overs.
///
/// `flipped_faces` is invariant to rigid motions (a handle rotated by 120° flips nothing): each vertex
/// gets the rotation R_v of the best rigid fit (Kabsch) of its one-ring rest → deformed, and face f
/// counts as flipped when Σ_{v∈f} (R_v n_f)·n'_f < 0, n_f and n'_f the rest and deformed unit
/// normals. `flipped_faces_vs_rest` is the plain n_f·n'_f < 0 count for reference.
/// \param support_face optional #F flags selecting the support statistics (nullptr: support empty).
/// \pre deformed.rows() == rest.V.rows(); finite.
/// The per-face values behind SurfaceDistortion (for per-face and per-vertex output, e.g. PLY
/// quantities): one entry per face of rest.F.
struct SurfaceDistortionFaces {
  std::vector<double> area_log;        ///< |ln(A'/A)|; 0 for a degenerate rest face
  std::vector<double> conformal;       ///< σ₁/σ₂, capped at kConformalCap; 1 for a degenerate rest face
  std::vector<double> rest_area;       ///< rest area A, 0 for a degenerate rest face (the averaging weight)
  std::vector<unsigned char> flipped;  ///< 1 where the face counts in SurfaceDistortion::flipped_faces
};
/// \param faces optional per-face output (filled, resized to #F).
SurfaceDistortion evaluate_surface_distortion(const Mesh& rest, const Positions& deformed,
                                              const std::vector<unsigned char>* support_face = nullptr,
                                              SurfaceDistortionFaces* faces = nullptr);

}  // namespace vfsd
