#pragma once
/// \file sparse_cholesky.h
/// The sparse Cholesky factorisation of the linear baselines (docs/baselines.md §1(b)): CHOLMOD
/// (SuiteSparse, supernodal on the system BLAS, OpenBLAS when installed) when this build has it,
/// Eigen's simplicial LLᵀ or LDLᵀ as the fallback, and the name of the one that ran for the report
/// (backend_info.sparse_solver). CHOLMOD's headers stay in sparse_cholesky.cpp.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <memory>
#include <string>

namespace vfsd {

enum class SparseCholeskyChoice {
  /// CHOLMOD when built with it, choosing supernodal or simplicial by its own flop-per-nonzero rule
  /// (supernodes pay only for a dense enough factor); else Eigen's simplicial. The default.
  Auto,
  Cholmod,     ///< CHOLMOD supernodal, always; InvalidInput when this build lacks it
  Simplicial,  ///< Eigen's SimplicialLLT / SimplicialLDLT
};

/// True when this build links CHOLMOD (VFSD_HAVE_CHOLMOD).
bool cholmod_available();

class SparseCholesky {
 public:
  /// \param ldlt the simplicial fallback is LDLᵀ (positive pivots checked) instead of LLᵀ.
  /// \throw InvalidInput for Cholmod in a build without it.
  explicit SparseCholesky(SparseCholeskyChoice choice = SparseCholeskyChoice::Auto, bool ldlt = false);
  ~SparseCholesky();
  SparseCholesky(SparseCholesky&&) noexcept;
  SparseCholesky& operator=(SparseCholesky&&) noexcept;

  /// Factorises the symmetric positive definite A (both triangles stored). With Auto, a CHOLMOD failure
  /// (not positive definite to its pivot test) falls back to the simplicial factorisation.
  /// \throw SolverFailure naming `what`, the size and the solver when no factorisation succeeds.
  void compute(const Eigen::SparseMatrix<double>& A, const std::string& what);
  /// A⁻¹ B. \pre compute() succeeded. \throw SolverFailure naming the solver on failure.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  /// "cholmod-supernodal", "cholmod-simplicial", "eigen-simplicial-llt" or "eigen-simplicial-ldlt" (of the
  /// last compute()), "" before.
  const std::string& solver_name() const { return name_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SparseCholeskyChoice choice_;
  bool ldlt_;
  std::string name_;
};

}  // namespace vfsd
