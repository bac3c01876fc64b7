#pragma once
/// \file constraint_split.h
/// What every boundary-constraint baseline needs from a Problem: the support S (free unknowns), the
/// rigid set H ∪ I (moved by T_λ) and the static set O ∪ Fx, with the bad-input checks of issue 4.

#include <string>
#include <vector>

#include "deform/deformer.h"

namespace vfsd {

struct ConstraintSplit {
  std::vector<int> free;        ///< S, ascending
  std::vector<int> rigid;       ///< H ∪ I, ascending
  std::vector<int> fixed;       ///< O ∪ Fx, ascending
  std::vector<int> free_index;  ///< #V: position of a vertex in `free`, -1 for constrained vertices
};

/// The vertex count of a problem whose regions label every vertex.
/// \throw InvalidInput naming `method` when `problem` is null or the labels do not match the vertices.
int require_labelled_problem(const Problem* problem, const std::string& method);

/// Splits the vertices and checks that the problem suits a constraint-based method.
/// \throw InvalidInput naming `method` and the cause when: the mesh has non-manifold edges; a face
///        touching the support or its one-ring is degenerate; the support is empty while both moving
///        and fixed vertices exist (the mesh would tear); a connected component of the support touches
///        no constrained vertex (the system is rank deficient).
ConstraintSplit split_constraints(const Problem& problem, const std::string& method);

/// Rest positions with H ∪ I replaced by T_λ(x) (O ∪ Fx bit-identical to rest).
Positions constrained_positions(const Problem& problem, const ConstraintSplit& split, double amount);

/// Adds vertex normals (timed in normals_ms) if `normals`, then require_finite_result.
void finish_result(DeformResult& result, const Problem& problem, bool normals, const std::string& method);

}  // namespace vfsd
