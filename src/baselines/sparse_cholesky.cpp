// The only translation unit with CHOLMOD's headers (Eigen/CholmodSupport includes cholmod.h).
#include "baselines/sparse_cholesky.h"

#include <Eigen/SparseCholesky>
#include <optional>

#ifdef VFSD_HAVE_CHOLMOD
#include <dlfcn.h>

#include <Eigen/CholmodSupport>
#include <cstdlib>
#include <mutex>
#endif

#include "core/errors.h"

namespace vfsd {

using SparseMatrixD = Eigen::SparseMatrix<double>;

#ifdef VFSD_HAVE_CHOLMOD
namespace {
/// OpenBLAS (when it is the system BLAS) runs single-threaded unless OPENBLAS_NUM_THREADS says otherwise:
/// the baselines are single-threaded, and OpenBLAS's spinning threads made one LSE solve take 0.04–6.4 s
/// on the oversubscribed 2-core machine (docs/baselines.md §0 item 4). Looked up at run time, so
/// reference BLAS (no such symbol) works as well.
void default_blas_threads() {
  static std::once_flag once;
  std::call_once(once, [] {
    if (std::getenv("OPENBLAS_NUM_THREADS") != nullptr) return;
    using SetThreads = void (*)(int);
    if (auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"))) set(1);
  });
}

/// Eigen's CholmodDecomposition, telling which factorisation CHOLMOD chose.
class Cholmod : public Eigen::CholmodDecomposition<SparseMatrixD> {
 public:
  bool supernodal() const { return m_cholmodFactor != nullptr && m_cholmodFactor->is_super; }
};
}  // namespace
#endif

struct SparseCholesky::Impl {
#ifdef VFSD_HAVE_CHOLMOD
  std::optional<Cholmod> cholmod;
#endif
  std::optional<Eigen::SimplicialLLT<SparseMatrixD>> llt;
  std::optional<Eigen::SimplicialLDLT<SparseMatrixD>> ldlt;
};

bool cholmod_available() {
#ifdef VFSD_HAVE_CHOLMOD
  return true;
#else
  return false;
#endif
}

SparseCholesky::SparseCholesky(SparseCholeskyChoice choice, bool ldlt)
    : impl_(std::make_unique<Impl>()), choice_(choice), ldlt_(ldlt) {
  VFSD_CHECK(choice != SparseCholeskyChoice::Cholmod || cholmod_available(),
             "sparse solver 'cholmod': this build has no CHOLMOD (install libsuitesparse-dev and reconfigure)");
}
SparseCholesky::~SparseCholesky() = default;
SparseCholesky::SparseCholesky(SparseCholesky&&) noexcept = default;
SparseCholesky& SparseCholesky::operator=(SparseCholesky&&) noexcept = default;

void SparseCholesky::compute(const SparseMatrixD& A, const std::string& what) {
  impl_ = std::make_unique<Impl>();
  name_.clear();
  std::string cholmod_failure;
#ifdef VFSD_HAVE_CHOLMOD
  if (choice_ != SparseCholeskyChoice::Simplicial) {
    default_blas_threads();
    auto& c = impl_->cholmod.emplace();
    // Auto: CHOLMOD's own rule (supernodal when flops / nnz(L) ≥ Common->supernodal_switch, default 40),
    // so a sparse factor (the membrane's) stays simplicial, where supernodes do not pay.
    c.setMode(choice_ == SparseCholeskyChoice::Cholmod ? Eigen::CholmodSupernodalLLt : Eigen::CholmodAuto);
    // A simplicial factor as LLᵀ, so a non-positive pivot fails as in the supernodal case (CHOLMOD's
    // LDLᵀ accepts negative pivots, and the baselines' systems must be positive definite).
    c.cholmod().final_asis = 0;
    c.cholmod().final_ll = 1;
    c.cholmod().print = 0;  // a non-positive-definite pivot is our error to report, not a line on stdout
    c.compute(A);
    if (c.info() == Eigen::Success) {
      name_ = c.supernodal() ? "cholmod-supernodal" : "cholmod-simplicial";
      return;
    }
    impl_->cholmod.reset();
    cholmod_failure = detail::concat("; CHOLMOD failed first (Eigen info ", static_cast<int>(c.info()), ")");
    if (choice_ == SparseCholeskyChoice::Cholmod)
      VFSD_THROW(SolverFailure, what, ": CHOLMOD supernodal Cholesky of ", A.rows(), "×", A.cols(), " (", A.nonZeros(),
                 " non-zeros) failed: not positive definite");
  }
#endif
  if (ldlt_) {
    auto& s = impl_->ldlt.emplace(A);
    if (s.info() != Eigen::Success)
      VFSD_THROW(SolverFailure, what, ": LDLT factorisation (", A.rows(), "×", A.cols(), ", ", A.nonZeros(),
                 " non-zeros) failed with Eigen info ", static_cast<int>(s.info()), cholmod_failure);
    if ((s.vectorD().array() <= 0.0).any())
      VFSD_THROW(SolverFailure, what, ": the system (", A.rows(), " unknowns) is not positive definite",
                 cholmod_failure);
    name_ = "eigen-simplicial-ldlt";
  } else {
    auto& s = impl_->llt.emplace(A);
    if (s.info() != Eigen::Success)
      VFSD_THROW(SolverFailure, what, ": Cholesky factorisation (", A.rows(), "×", A.cols(), ", ", A.nonZeros(),
                 " non-zeros) failed with Eigen info ", static_cast<int>(s.info()),
                 " (not positive definite)", cholmod_failure);
    name_ = "eigen-simplicial-llt";
  }
}

Eigen::MatrixXd SparseCholesky::solve(const Eigen::MatrixXd& B) const {
  Eigen::MatrixXd X;
  bool ok = false;
#ifdef VFSD_HAVE_CHOLMOD
  if (impl_->cholmod) {
    X = impl_->cholmod->solve(B);
    ok = impl_->cholmod->info() == Eigen::Success;
  }
#endif
  if (impl_->llt) {
    X = impl_->llt->solve(B);
    ok = impl_->llt->info() == Eigen::Success;
  } else if (impl_->ldlt) {
    X = impl_->ldlt->solve(B);
    ok = impl_->ldlt->info() == Eigen::Success;
  }
  if (!ok || !X.allFinite())
    VFSD_THROW(SolverFailure, "sparse solve (", name_.empty() ? "not factorised" : name_, ", ", B.rows(), "×",
               B.cols(), ") failed");
  return X;
}

}  // namespace vfsd
