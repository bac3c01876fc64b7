#pragma once
/// \file polyharmonic_deformer.h
/// Linear variational boundary-constraint deformation (Botsch & Kobbelt 2004; docs/baselines.md §1(b)):
/// Δᵏd = 0 on the support S, d = T_λ(x) − x on H ∪ I, d = 0 on O ∪ Fx, for k = 1 (`membrane`),
/// 2 (`thin-plate`) and 3 (`minimal-variation`). Cotangent weights and mixed Voronoi areas, symmetric
/// form K_ff d_f = −K_fH d_H with K_k = L_w (M⁻¹ L_w)^{k−1}, factorised once in prepare() with Eigen's
/// SimplicialLLT. Since the handle motion is affine, prepare() also solves for the 4-column basis
/// B = K_ff⁻¹(−K_fH [X_H 1]) and a frame is the product d_f = B [(R−I)ᵀ; tᵀ] (|S|×4 by 4×3).

#include <memory>

#include "baselines/sparse_cholesky.h"
#include "deform/deformer.h"

namespace vfsd {

struct PolyharmonicSettings {
  int order = 2;                ///< k ∈ {1, 2, 3}: membrane, thin plate, minimal variation. Default 2.
  bool use_basis = true;        ///< per frame: basis product (true, default) or 3 back-substitutions (false)
  bool compute_normals = true;  ///< recompute vertex normals of the deformed mesh. Default true.
  /// The factorisation of K_ff: CHOLMOD supernodal when built with it (Auto, default), else SimplicialLLT.
  SparseCholeskyChoice solver = SparseCholeskyChoice::Auto;
  /// \throw InvalidInput naming the field for an order outside [1, 3].
  void validate() const;
};

/// "membrane", "thin-plate" or "minimal-variation" for k = 1, 2, 3.
/// \throw InvalidInput for another order.
std::string polyharmonic_method_name(int order);

class PolyharmonicDeformer final : public Deformer {
 public:
  explicit PolyharmonicDeformer(PolyharmonicSettings settings = {});
  ~PolyharmonicDeformer() override;
  std::string method() const override;
  /// Builds K_k, factorises K_ff and computes the basis. Timed in setup_ms().
  /// \throw InvalidInput (naming the method) for the bad inputs of split_constraints and degenerate
  ///        faces; SolverFailure when the Cholesky factorisation fails (Eigen info code, matrix size).
  void prepare(std::shared_ptr<const Problem> problem) override;
  DeformResult deform(double amount) override;
  /// Relative residual ‖K_ff d_f + K_fH d_H‖ / ‖K_fH d_H‖ of the last deform() (0 when there was
  /// nothing to solve: empty support or a zero right-hand side). Computed on demand.
  double last_residual() const;
  /// {"sparse_solver", the factorisation that ran (SparseCholesky::solver_name())} after prepare().
  std::vector<std::pair<std::string, std::string>> backend_info() const override;

 private:
  struct Impl;
  PolyharmonicSettings settings_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfsd
