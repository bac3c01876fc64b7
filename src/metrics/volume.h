#pragma once
/// \file volume.h
/// Enclosed volume of the rest and deformed meshes with CGAL's PMP::volume, after the checks CGAL
/// itself only asserts (they vanish under NDEBUG): closed, manifold, consistently and outward oriented.

#include <optional>
#include <string>

#include "mesh/mesh.h"

namespace vfsd {

/// Why `mesh` does not bound a volume the way PMP::volume needs, or "" when it does: checks that
/// every directed edge (a,b) of F occurs exactly once and its twin (b,a) exactly once (closed,
/// edge-manifold, consistently oriented), and that the signed volume is positive (outward).
/// The message names the first offending edge (vertex indices) or the negative volume.
/// \pre F indices are in [0, #V) (validate_mesh passed).
std::string volume_precondition_failure(const Positions& V, const Faces& F);

/// Volume figures of one rest/deformed pair. All three are empty (null) with `null_reason` when the
/// rest mesh fails volume_precondition_failure(): an open mesh never gets a wrong number.
struct VolumeMetrics {
  std::optional<double> rest;        ///< PMP::volume of the rest mesh (> 0)
  std::optional<double> deformed;    ///< signed PMP::volume of the deformed positions (winding-number
                                     ///< integral, still meaningful when the deformed mesh self-intersects)
  std::optional<double> change_pct;  ///< 100·(deformed − rest)/rest
  std::string null_reason;           ///< empty when the figures are present
};

/// \param rest the rest mesh; \param deformed #V×3 positions over rest.F.
/// \pre deformed.rows() == rest.V.rows(), all finite (compute_metrics checks this).
VolumeMetrics evaluate_volume(const Mesh& rest, const Positions& deformed);

/// CGAL PMP::volume of (V, F) without any check (the raw signed sum over faces).
/// \pre F is a closed, consistently oriented triangle mesh over V.
double cgal_volume(const Positions& V, const Faces& F);

}  // namespace vfsd
