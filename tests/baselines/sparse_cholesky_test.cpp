// The sparse Cholesky of the linear baselines: CHOLMOD supernodal and Eigen's simplicial factorisations
// solve the same systems, the fallback and the reported solver name.
#include "baselines/sparse_cholesky.h"

#include <gtest/gtest.h>

#include "baselines/lse_deformer.h"
#include "baselines/polyharmonic_deformer.h"
#include "core/errors.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

/// The 2D grid Laplacian plus `shift` on the diagonal (SPD for shift > 0), side × side unknowns.
Eigen::SparseMatrix<double> grid_laplacian(int side, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [side](int i, int j) { return i * side + j; };
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.0 + shift);
      if (i + 1 < side) t.emplace_back(id(i, j), id(i + 1, j), -1.0), t.emplace_back(id(i + 1, j), id(i, j), -1.0);
      if (j + 1 < side) t.emplace_back(id(i, j), id(i, j + 1), -1.0), t.emplace_back(id(i, j + 1), id(i, j), -1.0);
    }
  Eigen::SparseMatrix<double> A(side * side, side * side);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

TEST(SparseCholesky, EveryChoiceSolvesTheSystem) {
  const auto A = grid_laplacian(40, 0.01);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3);
  std::vector<std::pair<SparseCholeskyChoice, bool>> choices = {{SparseCholeskyChoice::Simplicial, false},
                                                                {SparseCholeskyChoice::Simplicial, true},
                                                                {SparseCholeskyChoice::Auto, false}};
  if (cholmod_available()) choices.emplace_back(SparseCholeskyChoice::Cholmod, true);
  for (const auto& [choice, ldlt] : choices) {
    SparseCholesky c(choice, ldlt);
    EXPECT_EQ(c.solver_name(), "");
    c.compute(A, "grid");
    const Eigen::MatrixXd X = c.solve(B);
    EXPECT_LE((A * X - B).norm(), 1e-10 * B.norm()) << c.solver_name();
    if (choice == SparseCholeskyChoice::Simplicial)
      EXPECT_EQ(c.solver_name(), ldlt ? "eigen-simplicial-ldlt" : "eigen-simplicial-llt");
    else if (choice == SparseCholeskyChoice::Cholmod)
      EXPECT_EQ(c.solver_name(), "cholmod-supernodal");
    else if (cholmod_available())
      EXPECT_EQ(c.solver_name().rfind("cholmod-", 0), 0u) << c.solver_name();
  }
}

TEST(SparseCholesky, IndefiniteSystemsFailWithTheirName) {
  const auto A = grid_laplacian(10, -4.5);  // eigenvalues 4 − 4.5 − 2cos… include negative ones
  for (bool ldlt : {false, true}) {
    SparseCholesky c(SparseCholeskyChoice::Auto, ldlt);
    try {
      c.compute(A, "grid");
      FAIL() << "no SolverFailure";
    } catch (const SolverFailure& e) {
      EXPECT_NE(std::string(e.what()).find("grid"), std::string::npos) << e.what();
    }
  }
  if (cholmod_available()) {
    SparseCholesky c(SparseCholeskyChoice::Cholmod);
    EXPECT_THROW(c.compute(A, "grid"), SolverFailure);
  } else {
    EXPECT_THROW(SparseCholesky(SparseCholeskyChoice::Cholmod), InvalidInput);
  }
}

// The baselines give the same surface with either factorisation, and say which one ran.
TEST(SparseCholesky, BaselinesAgreeAcrossSolversAndReportThem) {
  const auto p = test::cylinder_problem();
  const auto solver_of = [](const Deformer& d) {
    for (const auto& [k, v] : d.backend_info())
      if (k == "sparse_solver") return v;
    return std::string();
  };
  PolyharmonicDeformer simplicial({.order = 2, .solver = SparseCholeskyChoice::Simplicial});
  PolyharmonicDeformer automatic({.order = 2});
  simplicial.prepare(p);
  automatic.prepare(p);
  EXPECT_EQ(solver_of(simplicial), "eigen-simplicial-llt");
  EXPECT_EQ(solver_of(automatic).rfind(cholmod_available() ? "cholmod-" : "eigen-simplicial-llt", 0), 0u);
  EXPECT_LE((simplicial.deform(1.0).positions - automatic.deform(1.0).positions).cwiseAbs().maxCoeff(),
            1e-9 * p->bbox_diagonal);
  LseDeformer lse_s({.solver = SparseCholeskyChoice::Simplicial});
  LseDeformer lse_a;
  lse_s.prepare(p);
  lse_a.prepare(p);
  EXPECT_EQ(solver_of(lse_s), "eigen-simplicial-ldlt");
  EXPECT_EQ(solver_of(lse_a).rfind(cholmod_available() ? "cholmod-" : "eigen-simplicial-ldlt", 0), 0u);
  EXPECT_LE((lse_s.deform(1.0).positions - lse_a.deform(1.0).positions).cwiseAbs().maxCoeff(),
            1e-9 * p->bbox_diagonal);
  EXPECT_LE(lse_a.last_residual(), 1e-9);
}

}  // namespace
}  // namespace vfsd
