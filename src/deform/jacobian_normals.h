#pragma once
/// \file jacobian_normals.h
/// Normals from the Jacobian (paper Sec. 5's alternative to recomputing mesh normals; docs/method.md
/// "Jacobian normals"): a rest normal n is carried by the deformation gradient F of the piecewise VFSD
/// deformation as n' ∝ F⁻ᵀ n (cofactor transport of a surface normal). F is R_λ on H ∪ I (the closed-form
/// rigid motion), I on O ∪ Fx and, on the support, the variational equation integrated along the path line
/// (deform/flow_gradient.h). The angle between these normals and the deformed mesh's normals is large where
/// the mesh under-resolves the flow: a fold-over predictor, and the second criterion of the refinement
/// (deform/refinement.h).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "deform/problem.h"
#include "deform/regions.h"

namespace vfsd {

/// F of the piecewise deformation under `motion` at `points` (rows), each with its region label.
/// Support points are integrated in parallel (`threads`: 0 = all), the others are closed form.
/// \throw IntegrationFailure where a support path line cannot be integrated.
std::vector<Eigen::Matrix3d> deformation_gradients(const Problem& problem, const RigidMotion& motion,
                                                   const Positions& points, const std::vector<Region>& labels,
                                                   int threads = 0);

/// Where deformation_gradients_or_fail could not integrate F.
struct GradientFailures {
  std::vector<unsigned char> failed;  ///< per point: 1 where F could not be integrated (F left = I)
  long long retried = 0;              ///< points that failed at the problem's settings and were retried
  long long count = 0;                ///< points that failed the retry too (failed[i] = 1)
  std::string first_reason;           ///< the retry's failure message of the lowest such point; "" when none
};

/// deformation_gradients that never throws for a path line: a support point whose variational
/// integration fails at the problem's settings is retried once with the step floor h_min lowered 1000×
/// (max_steps unchanged, which bounds the retry's cost; where J_v jumps across a segment's end-cap plane, §4b, the F components of the
/// error estimate ask for steps far below the position's); if that fails too, failures->failed[i] = 1
/// and F[i] = I. \pre failures != nullptr.
std::vector<Eigen::Matrix3d> deformation_gradients_or_fail(const Problem& problem, const RigidMotion& motion,
                                                           const Positions& points,
                                                           const std::vector<Region>& labels, int threads,
                                                           GradientFailures* failures);

/// n'_v = F_v⁻ᵀ n_v normalised (zero where n_v is zero). \pre F.size() == rest_normals.rows().
Positions transport_normals(const std::vector<Eigen::Matrix3d>& F, const Positions& rest_normals);

/// Angle in radians between rows a_v and b_v (unit vectors; 0 where either is zero).
std::vector<double> normal_angles(const Positions& a, const Positions& b);

/// The Jacobian normals of the problem's vertices under amount λ: rest mesh normals (vertex_normals of
/// the rest mesh) transported by deformation_gradients of every vertex.
struct JacobianNormals {
  Positions normals;                        ///< #V×3 unit normals F⁻ᵀ n / |F⁻ᵀ n|
  std::vector<Eigen::Matrix3d> gradients;   ///< #V deformation gradients
  double ms = 0.0;                          ///< wall time (gradients and transport)
};
JacobianNormals jacobian_normals(const Problem& problem, double amount, int threads = 0);

}  // namespace vfsd
