#pragma once
/// \file refinement.h
/// Flow-adaptive refinement (docs/method.md "Flow-adaptive refinement", issue: fold-over free in fact):
/// the continuous VFSD flow is a diffeomorphism, but the piecewise-linear surface between mapped vertices
/// departs from the continuous image where edges are long against the flow's length scale. Each round maps
/// the rest midpoint m of every candidate edge {a, b} (one that is neither rigid at both ends nor static at
/// both ends) by the piecewise deformation φ at λ = 1 and compares it with ½(φ(a) + φ(b)); edges over a
/// criterion (RefineSettings: chord deviation over ε × diagonal, over a fraction of the deformed length, or
/// at a vertex whose Jacobian normal and mesh normal disagree) are split in the REST mesh by conforming
/// longest-edge bisection (mesh/edge_bisection.h), and only the new vertices are mapped. The rest mesh keeps
/// its geometry (new vertices are midpoints of rest edges: the same surface and volume), original vertices
/// keep their indices, new ones are appended. The refined problem is then deformed like any other, for every
/// amount (the refinement is computed for λ = 1 and reused). A DOPRI5 refinement that stops at the noise
/// floor is run again with RK4 on one step sequence for every path line (RefineSettings::coherent_steps),
/// and the refined problem then integrates with that RK4.
///
/// Regions of a new vertex: the continuous region function at its rest position: the inner band where the
/// inner tube holds it, the outer band where the outer tube does, otherwise the label of a non-band end of
/// its edge (a band separates H, S and Fx, so the two ends never disagree), and for an edge with both ends
/// on bands the non-band label of the opposite vertices of its faces (the nearer one), else the support.

#include <functional>
#include <memory>
#include <vector>

#include "deform/problem.h"
#include "deform/refine_settings.h"
#include "deform/vfsd_deformer.h"

namespace vfsd {

struct Refinement {
  std::shared_ptr<Problem> problem;  ///< the refined problem (rest mesh, adjacency, regions; rest as before)
  Positions deformed;                ///< its vertices under λ = 1 (what VfsdDeformer gives on it)
  RefineReport report;
};

/// The fold criterion's finder (RefineSettings::fold_rounds): given the current refined rest mesh, its
/// λ = 1 positions, the unrefined face of every face and the region of every vertex, the faces to split:
/// those of the deformed mesh's new self-intersecting pairs that the refinement can resolve. deform/ has no
/// intersection test of its own; the vfsd-refined method passes one built on the metrics' CGAL test.
using FoldFinder = std::function<std::vector<int>(const Mesh& rest, const Positions& deformed,
                                                  const std::vector<int>& face_origin,
                                                  const std::vector<Region>& labels)>;

/// Refines `problem` for its full motion. `vfsd` runs the λ = 1 deformation and integrates the midpoints
/// (threads, kernel; its pre-flight refuses a touching motion as the deformer does).
/// \throw InvalidInput for invalid settings or a pre-flight refusal; SolverFailure where a path line fails.
/// \param folds the fold criterion's finder; empty: that criterion is off.
Refinement refine_problem(std::shared_ptr<const Problem> problem, const RefineSettings& settings,
                          const VfsdSettings& vfsd = {}, const FoldFinder& folds = {});

}  // namespace vfsd
