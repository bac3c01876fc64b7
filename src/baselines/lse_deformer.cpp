#include "baselines/lse_deformer.h"

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "baselines/constraint_split.h"
#include "baselines/laplacian_operators.h"
#include "core/errors.h"
#include "core/timer.h"

namespace vfsd {

struct LseDeformer::Impl {
  std::shared_ptr<const Problem> problem;
  ConstraintSplit split;
  SparseMatrix N;        // A_fᵀ A_c: 3|S| × 3#V (columns of free vertices are empty)
  SparseMatrix normal;   // A_fᵀ A_f
  SparseCholesky ldlt;
  Eigen::VectorXd last_x, last_b;
};

LseDeformer::LseDeformer(LseSettings settings) : settings_(settings) { settings_.validate(); }
LseDeformer::~LseDeformer() = default;

namespace {

/// The Laplacian weights w_j of vertex i's one-ring: uniform 1/d, or its cotangent weights normalised to
/// sum 1 (from the cotangent stiffness matrix Lw).
Eigen::VectorXd one_ring_weights(int i, const std::vector<int>& ring, const SparseMatrix* Lw) {
  const int d = static_cast<int>(ring.size());
  Eigen::VectorXd w(d);
  if (!Lw) {
    w.setConstant(1.0 / d);
    return w;
  }
  for (int j = 0; j < d; ++j) w(j) = -Lw->coeff(i, ring[j]);
  const double sw = w.sum();
  VFSD_CHECK(sw > 0.0 && std::isfinite(sw), "lse: vertex ", i, ": cotangent weights of its one-ring sum to ", sw,
             " (obtuse or degenerate triangles); use uniform weights");
  w /= sw;
  return w;
}

/// Row block i of the LSE energy (docs/baselines.md §1(b)): T_i δ_i − L(x′)_i = G b′ with b′ the deformed
/// positions of verts = (i, ring...), T_i the similarity fitted to the one-ring (linearised rotation,
/// scale, translation), δ_i the rest Laplacian. G is 3 × 3·(d + 1).
Eigen::MatrixXd lse_row_block(const Mesh& mesh, int i, const std::vector<int>& verts, const Eigen::VectorXd& w) {
  const int m = static_cast<int>(verts.size()), d = m - 1;
  // Rest one-ring relative to x_i (the linear part of the fit does not depend on the origin).
  const Eigen::Vector3d xi = mesh.V.row(i).transpose();
  Eigen::MatrixXd A(3 * m, 7);
  for (int j = 0; j < m; ++j) {
    const Eigen::Vector3d p = mesh.V.row(verts[j]).transpose() - xi;
    A.row(3 * j + 0) << p.x(), 0, p.z(), -p.y(), 1, 0, 0;
    A.row(3 * j + 1) << p.y(), -p.z(), 0, p.x(), 0, 1, 0;
    A.row(3 * j + 2) << p.z(), p.y(), -p.x(), 0, 0, 0, 1;
  }
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();
  for (int j = 0; j < d; ++j) delta -= w(j) * (mesh.V.row(verts[j + 1]).transpose() - xi);
  const Eigen::Matrix<double, 7, 7> AtA = A.transpose() * A;
  Eigen::FullPivLU<Eigen::Matrix<double, 7, 7>> lu(AtA);
  VFSD_CHECK(lu.rank() == 7, "lse: the one-ring of vertex ", i, " (", d,
             " neighbours) is degenerate: its similarity fit is singular");
  const Eigen::MatrixXd fit = lu.solve(A.transpose());  // 7 × 3m: (s, h, t) from b′
  Eigen::Matrix<double, 3, 7> D;
  D << delta.x(), 0, delta.z(), -delta.y(), 0, 0, 0,  //
      delta.y(), -delta.z(), 0, delta.x(), 0, 0, 0,   //
      delta.z(), delta.y(), -delta.x(), 0, 0, 0, 0;
  Eigen::MatrixXd G = D * fit;  // 3 × 3m: T_i δ_i = G b′
  // minus L(x′)_i = x′_i − Σ w_j x′_j
  for (int c = 0; c < 3; ++c) {
    G(c, c) -= 1.0;
    for (int j = 0; j < d; ++j) G(c, 3 * (j + 1) + c) += w(j);
  }
  return G;
}

/// A_f, A_c from their triplets, the normal equations A_fᵀA_f (factorised) and A_fᵀA_c.
void factorise(const std::vector<Eigen::Triplet<double>>& tf, const std::vector<Eigen::Triplet<double>>& tc,
               int rows, int nf, int n, SparseMatrix& normal, SparseMatrix& N,
               SparseCholesky& ldlt) {
  SparseMatrix Af(3 * rows, 3 * nf), Ac(3 * rows, 3 * n);
  Af.setFromTriplets(tf.begin(), tf.end());
  Ac.setFromTriplets(tc.begin(), tc.end());
  const SparseMatrix Aft = Af.transpose();
  normal = (Aft * Af).pruned();
  N = (Aft * Ac).pruned();
  ldlt.compute(normal, "lse: the normal equations");
}

}  // namespace

void LseDeformer::prepare(std::shared_ptr<const Problem> problem) {
  VFSD_CHECK(problem != nullptr, "lse: no problem given");
  Stopwatch watch;
  auto impl = std::make_unique<Impl>();
  impl->problem = problem;
  impl->split = split_constraints(*problem, "lse");
  const ConstraintSplit& s = impl->split;
  const Mesh& mesh = problem->rest;
  const auto& adj = problem->adjacency;
  const int n = mesh.num_vertices();
  const int nf = static_cast<int>(s.free.size());
  if (nf > 0) {
    SparseMatrix Lw;
    if (settings_.cotangent_weights) {
      try {
        Lw = cotangent_stiffness(mesh.V, mesh.F);
      } catch (const InvalidInput& e) {
        VFSD_THROW(InvalidInput, "lse: ", e.what());
      }
    }
    // Rows: support vertices and constrained vertices with a support neighbour.
    std::vector<int> rows;
    for (int v = 0; v < n; ++v) {
      bool involved = s.free_index[v] >= 0;
      for (int u : adj[v]) involved = involved || s.free_index[u] >= 0;
      if (involved && !adj[v].empty()) rows.push_back(v);
    }
    std::vector<Eigen::Triplet<double>> tf, tc;  // A_f and A_c
    int r = 0;
    for (int i : rows) {
      std::vector<int> verts = {i};
      verts.insert(verts.end(), adj[i].begin(), adj[i].end());
      const Eigen::MatrixXd G =
          lse_row_block(mesh, i, verts, one_ring_weights(i, adj[i], settings_.cotangent_weights ? &Lw : nullptr));
      for (int c = 0; c < 3; ++c)
        for (std::size_t j = 0; j < verts.size(); ++j)
          for (int e = 0; e < 3; ++e) {
            const double g = G(c, 3 * static_cast<Eigen::Index>(j) + e);
            if (g == 0.0) continue;
            const int v = verts[j];
            if (s.free_index[v] >= 0)
              tf.emplace_back(3 * r + c, 3 * s.free_index[v] + e, g);
            else
              tc.emplace_back(3 * r + c, 3 * v + e, g);
          }
      ++r;
    }
    impl->ldlt = SparseCholesky(settings_.solver, /*ldlt=*/true);
    factorise(tf, tc, r, nf, n, impl->normal, impl->N, impl->ldlt);
  }
  impl_ = std::move(impl);
  setup_ms_ = watch.elapsed_ms();
}

DeformResult LseDeformer::deform(double amount) {
  require_deformable(impl_ != nullptr, amount);
  Impl& m = *impl_;
  const Problem& P = *m.problem;
  DeformResult result;
  Stopwatch watch;
  result.positions = constrained_positions(P, m.split, amount);
  const int nf = static_cast<int>(m.split.free.size());
  if (nf > 0) {
    const int n = P.rest.num_vertices();
    // x_c: constrained positions, row-major (3v + c); the free entries meet empty columns of N.
    Eigen::VectorXd xc(3 * n);
    for (int v = 0; v < n; ++v) xc.segment<3>(3 * v) = result.positions.row(v).transpose();
    Eigen::VectorXd b = -(m.N * xc);
    Eigen::VectorXd x = m.ldlt.solve(b);
    for (int i = 0; i < nf; ++i) result.positions.row(m.split.free[i]) = x.segment<3>(3 * i).transpose();
    m.last_x = std::move(x);
    m.last_b = std::move(b);
  }
  result.deform_ms = watch.elapsed_ms();
  finish_result(result, P, settings_.compute_normals, "lse");
  return result;
}

double LseDeformer::last_residual() const {
  if (!impl_ || impl_->last_x.size() == 0) return 0.0;
  const double bn = impl_->last_b.norm();
  if (bn == 0.0) return 0.0;
  return (impl_->normal * impl_->last_x - impl_->last_b).norm() / bn;
}

std::vector<std::pair<std::string, std::string>> LseDeformer::backend_info() const {
  if (!impl_ || impl_->ldlt.solver_name().empty()) return {};
  return {{"sparse_solver", impl_->ldlt.solver_name()}};
}

}  // namespace vfsd
