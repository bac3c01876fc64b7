#include "baselines/polyharmonic_deformer.h"

#include <Eigen/SparseCholesky>

#include "baselines/constraint_split.h"
#include "baselines/laplacian_operators.h"
#include "core/errors.h"
#include "core/timer.h"

namespace vfsd {

namespace {

/// Selection of the rows `rows` and columns `cols` (index lists) of a square sparse matrix.
SparseMatrix select_block(const SparseMatrix& K, const std::vector<int>& row_index, int num_rows,
                          const std::vector<int>& col_index, int num_cols) {
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < K.outerSize(); ++c) {
    const int cc = col_index[c];
    if (cc < 0) continue;
    for (SparseMatrix::InnerIterator it(K, c); it; ++it) {
      const int rr = row_index[it.row()];
      if (rr >= 0) t.emplace_back(rr, cc, it.value());
    }
  }
  SparseMatrix B(num_rows, num_cols);
  B.setFromTriplets(t.begin(), t.end());
  B.makeCompressed();
  return B;
}

}  // namespace

struct PolyharmonicDeformer::Impl {
  std::shared_ptr<const Problem> problem;
  ConstraintSplit split;
  SparseMatrix Kff, KfH;
  SparseCholesky chol;
  Eigen::MatrixXd basis;   // |S|×4
  Eigen::MatrixXd XH;      // |H∪I|×3 rest positions
  // last frame, for last_residual()
  Eigen::MatrixXd last_df, last_dH;
};

void PolyharmonicSettings::validate() const {
  VFSD_CHECK(order >= 1 && order <= 3, "polyharmonic settings: order must be 1, 2 or 3, got ", order);
}

std::string polyharmonic_method_name(int order) {
  switch (order) {
    case 1: return "membrane";
    case 2: return "thin-plate";
    case 3: return "minimal-variation";
    default: VFSD_THROW(InvalidInput, "polyharmonic: order must be 1, 2 or 3, got ", order);
  }
}

PolyharmonicDeformer::PolyharmonicDeformer(PolyharmonicSettings settings) : settings_(settings) {
  settings_.validate();
}

PolyharmonicDeformer::~PolyharmonicDeformer() = default;

std::string PolyharmonicDeformer::method() const { return polyharmonic_method_name(settings_.order); }

void PolyharmonicDeformer::prepare(std::shared_ptr<const Problem> problem) {
  const std::string name = method();
  VFSD_CHECK(problem != nullptr, name, ": no problem given");
  Stopwatch watch;
  auto impl = std::make_unique<Impl>();
  impl->problem = problem;
  impl->split = split_constraints(*problem, name);
  const ConstraintSplit& s = impl->split;
  const Mesh& mesh = problem->rest;
  const int n = mesh.num_vertices();
  impl->XH.resize(static_cast<int>(s.rigid.size()), 3);
  for (int i = 0; i < static_cast<int>(s.rigid.size()); ++i) impl->XH.row(i) = mesh.V.row(s.rigid[i]);
  if (!s.free.empty()) {
    SparseMatrix L, K;
    Eigen::VectorXd Minv;
    try {
      L = cotangent_stiffness(mesh.V, mesh.F);
      const Eigen::VectorXd A = mixed_voronoi_areas(mesh.V, mesh.F);
      Minv = (A.array() > 0.0).select(A.cwiseInverse(), 0.0);
    } catch (const InvalidInput& e) {
      VFSD_THROW(InvalidInput, name, ": ", e.what());
    }
    K = L;
    for (int p = 1; p < settings_.order; ++p) {
      SparseMatrix MK = Minv.asDiagonal() * K;
      K = (L * MK).pruned();
    }
    std::vector<int> rigid_index(n, -1);
    for (int i = 0; i < static_cast<int>(s.rigid.size()); ++i) rigid_index[s.rigid[i]] = i;
    const int nf = static_cast<int>(s.free.size());
    impl->Kff = select_block(K, s.free_index, nf, s.free_index, nf);
    impl->KfH = select_block(K, s.free_index, nf, rigid_index, static_cast<int>(s.rigid.size()));
    impl->chol = SparseCholesky(settings_.solver);
    impl->chol.compute(impl->Kff, name + ": K_ff");
    Eigen::MatrixXd XH1(impl->XH.rows(), 4);
    XH1.leftCols(3) = impl->XH;
    XH1.col(3).setOnes();
    const Eigen::MatrixXd rhs = -(impl->KfH * XH1);
    try {
      impl->basis = impl->chol.solve(rhs);
    } catch (const SolverFailure& e) {
      VFSD_THROW(SolverFailure, name, ": the basis solve failed (", nf, " free vertices): ", e.what());
    }
  }
  impl_ = std::move(impl);
  setup_ms_ = watch.elapsed_ms();
}

DeformResult PolyharmonicDeformer::deform(double amount) {
  const std::string name = method();
  require_deformable(impl_ != nullptr, amount);
  Impl& m = *impl_;
  const Problem& P = *m.problem;
  DeformResult result;
  Stopwatch watch;
  result.positions = constrained_positions(P, m.split, amount);
  const int nf = static_cast<int>(m.split.free.size());
  m.last_df.resize(0, 3);
  m.last_dH.resize(0, 3);
  if (nf > 0) {
    const RigidMotion motion = P.motion.scaled(amount);
    // T(x) = R x + t, so d_H = [X_H 1] [(R − I)ᵀ; tᵀ]
    Eigen::Matrix<double, 4, 3> C;
    C.topRows<3>() = (motion.rotation_at(1.0) - Eigen::Matrix3d::Identity()).transpose();
    C.row(3) = motion.apply(Eigen::Vector3d::Zero()).transpose();
    Eigen::MatrixXd dH(m.XH.rows(), 3);
    for (int i = 0; i < static_cast<int>(m.split.rigid.size()); ++i)
      dH.row(i) = result.positions.row(m.split.rigid[i]) - m.XH.row(i);
    Eigen::MatrixXd df;
    if (settings_.use_basis) {
      df = m.basis * C;
    } else {
      df = m.chol.solve(-(m.KfH * dH));
    }
    for (int i = 0; i < nf; ++i) {
      const int v = m.split.free[i];
      result.positions.row(v) = P.rest.V.row(v) + df.row(i);
    }
    m.last_df = std::move(df);
    m.last_dH = std::move(dH);
  }
  result.deform_ms = watch.elapsed_ms();
  finish_result(result, P, settings_.compute_normals, name);
  return result;
}

double PolyharmonicDeformer::last_residual() const {
  if (!impl_ || impl_->last_df.rows() == 0) return 0.0;
  const Eigen::MatrixXd b = -(impl_->KfH * impl_->last_dH);
  const double bn = b.norm();
  if (bn == 0.0) return 0.0;
  return (impl_->Kff * impl_->last_df - b).norm() / bn;
}

std::vector<std::pair<std::string, std::string>> PolyharmonicDeformer::backend_info() const {
  if (!impl_ || impl_->chol.solver_name().empty()) return {};
  return {{"sparse_solver", impl_->chol.solver_name()}};
}

}  // namespace vfsd
