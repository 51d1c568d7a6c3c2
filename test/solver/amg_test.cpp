// hypre BoomerAMG-preconditioned CG (solver/amg.hpp) against Eigen's direct solver.
#include "solver/amg.hpp"

#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <random>

#include "core/error.hpp"

namespace sbrm {
namespace {

// An anisotropic 3D Laplacian on an n^3 grid (kz = 0.1, as the pressure systems' kv/kh), with a
// Dirichlet layer folded into the diagonal so the matrix is SPD.
Eigen::SparseMatrix<double> laplacian(int n, double scale) {
  std::vector<Eigen::Triplet<double>> t;
  auto id = [n](int i, int j, int k) { return i + n * (j + n * k); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int r = id(i, j, k);
        double diag = 0;
        const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                              {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
        for (int q = 0; q < 6; ++q) {
          const double w = scale * (q >= 4 ? 0.1 : 1.0);
          diag += w;
          const auto& c = nb[q];
          if (c[0] >= 0 && c[0] < n && c[1] >= 0 && c[1] < n && c[2] >= 0 && c[2] < n)
            t.emplace_back(r, id(c[0], c[1], c[2]), -w);
        }
        t.emplace_back(r, r, diag);
      }
  Eigen::SparseMatrix<double> A(n * n * n, n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

TEST(Amg, SolvesAnAnisotropicLaplacianLikeTheDirectSolver) {
  const Eigen::SparseMatrix<double> A = laplacian(20, 1.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd b(A.rows());
  for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = u(rng);
  const Eigen::VectorXd exact = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>(A).solve(b);
  AmgCg amg;
  amg.set_matrix(static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
  const size_t it = amg.solve(b.data(), x.data(), 1e-10);
  EXPECT_GT(it, 0u);
  EXPECT_LT(it, 40u) << "multigrid should need few iterations on a Laplacian";
  EXPECT_LT((A * x - b).norm() / b.norm(), 1e-10);
  EXPECT_LT((x - exact).norm() / exact.norm(), 1e-8);
}

TEST(Amg, NewValuesOnTheSamePatternAreUsedWithOrWithoutANewHierarchy) {
  const Eigen::SparseMatrix<double> A1 = laplacian(12, 1.0), A3 = laplacian(12, 3.0);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(A1.rows());
  AmgCg amg;
  amg.set_matrix(static_cast<int>(A1.rows()), A1.outerIndexPtr(), A1.innerIndexPtr(), A1.valuePtr());
  Eigen::VectorXd x1 = Eigen::VectorXd::Zero(A1.rows());
  amg.solve(b.data(), x1.data(), 1e-11);
  // The matrix scaled by 3: the old hierarchy still preconditions, the answer is x1 / 3.
  amg.set_matrix(static_cast<int>(A3.rows()), A3.outerIndexPtr(), A3.innerIndexPtr(), A3.valuePtr());
  Eigen::VectorXd x3 = Eigen::VectorXd::Zero(A3.rows());
  amg.solve(b.data(), x3.data(), 1e-11);
  EXPECT_LT((3.0 * x3 - x1).norm() / x1.norm(), 1e-9);
  amg.refresh();
  Eigen::VectorXd y3 = Eigen::VectorXd::Zero(A3.rows());
  amg.solve(b.data(), y3.data(), 1e-11);
  EXPECT_LT((y3 - x3).norm() / x3.norm(), 1e-9);
}

TEST(Amg, AnUnreachableToleranceIsReportedNotReturned) {
  const Eigen::SparseMatrix<double> A = laplacian(10, 1.0);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(A.rows()), x = Eigen::VectorXd::Zero(A.rows());
  AmgCg amg;
  amg.set_matrix(static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr());
  EXPECT_THROW(amg.solve(b.data(), x.data(), 1e-30, 3), NotConverged);
}

}  // namespace
}  // namespace sbrm
