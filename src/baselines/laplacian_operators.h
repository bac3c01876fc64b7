#pragma once
/// \file laplacian_operators.h
/// Discrete differential operators of the Laplacian baselines (docs/baselines.md §1(b)): the cotangent
/// stiffness matrix L_w and the mixed Voronoi lumped mass of Meyer et al. 2003. Δ = −M⁻¹ L_w.

#include <Eigen/SparseCore>

#include "mesh/mesh.h"

namespace vfsd {

using SparseMatrix = Eigen::SparseMatrix<double>;  ///< column-major, int indices

/// Index of the first face whose cotangents are not finite (zero area: collinear or coincident
/// corners), or -1 if there is none.
int first_degenerate_face(const Positions& V, const Faces& F);

/// Cotangent stiffness L_w (#V×#V, symmetric positive semi-definite): (L_w)_ij = −w_ij,
/// (L_w)_ii = Σ_j w_ij, w_ij = ½(cot α_ij + cot β_ij) summed over the faces sharing edge ij.
/// Boundary edges get the single cotangent; isolated vertices get empty rows.
/// \throw InvalidInput naming the face and its vertices when a face is degenerate.
SparseMatrix cotangent_stiffness(const Positions& V, const Faces& F);

/// Mixed Voronoi area A_i per vertex (#V): Voronoi area for non-obtuse triangles, area/2 at an
/// obtuse corner and area/4 at the two others. Σ A_i equals the surface area. 0 for isolated vertices.
/// \throw InvalidInput naming the face when a face is degenerate.
Eigen::VectorXd mixed_voronoi_areas(const Positions& V, const Faces& F);

}  // namespace vfsd
