#pragma once
/// \file lse_deformer.h
/// Laplacian surface editing (Sorkine et al. 2004, SGP; docs/baselines.md §1(b)) with implicit linearised
/// similarity transforms per one-ring: minimise Σ_i ‖T_i(x′) δ_i − L(x′)_i‖² over the rows i of the
/// support and its constrained one-ring, where T_i = s I + [h]× is the least-squares fit of the rest
/// one-ring to the unknown deformed one-ring (so T_i δ_i is linear in x′). Hard constraints on H ∪ I
/// (T_λ(x)) and O ∪ Fx (rest) are eliminated; the normal equations A_fᵀ A_f (3|S| unknowns, x/y/z
/// coupled) are factorised once in prepare(); a frame is one sparse product and one solve.

#include <memory>

#include "baselines/sparse_cholesky.h"
#include "deform/deformer.h"

namespace vfsd {

struct LseSettings {
  bool cotangent_weights = false;  ///< δ and L with cotangent instead of uniform weights (paper: uniform). Default false.
  bool compute_normals = true;     ///< recompute vertex normals of the deformed mesh. Default true.
  /// The factorisation of A_fᵀA_f: CHOLMOD supernodal when built with it (Auto, default), else
  /// SimplicialLDLT (positive pivots checked).
  SparseCholeskyChoice solver = SparseCholeskyChoice::Auto;
  void validate() const {}
};

class LseDeformer final : public Deformer {
 public:
  explicit LseDeformer(LseSettings settings = {});
  ~LseDeformer() override;
  std::string method() const override { return "lse"; }
  /// Assembles A, eliminates the constrained columns, factorises A_fᵀA_f (SimplicialLDLT).
  /// \throw InvalidInput (naming "lse") for the bad inputs of split_constraints and a one-ring whose
  ///        similarity fit is singular; SolverFailure when the factorisation fails.
  void prepare(std::shared_ptr<const Problem> problem) override;
  DeformResult deform(double amount) override;
  /// Relative residual of the normal equations ‖A_fᵀA_f x_f − b‖/‖b‖ of the last deform().
  double last_residual() const;
  /// {"sparse_solver", the factorisation that ran (SparseCholesky::solver_name())} after prepare().
  std::vector<std::pair<std::string, std::string>> backend_info() const override;

 private:
  struct Impl;
  LseSettings settings_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfsd
