// The pressure solver (solver/pressure_solver.hpp) alone, on structured tet meshes: exact linear
// fields, manufactured solutions of random systems, a reused pattern with new values.
#include "solver/pressure_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"
#include "test/solver/box_mesh.hpp"

namespace sbrm {
namespace {

using test::box_mesh;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The residual of sum_j c_e (p_i - p_j) = q_i at the free nodes, relative to |q + Dirichlet terms|,
// computed here from the equation (not from the solver's matrix).
double relative_residual(const DualMesh& d, const std::vector<double>& dirichlet,
                         const std::vector<double>& c, const std::vector<double>& q,
                         const std::vector<double>& p) {
  std::vector<double> r(p.size(), 0.0), b(p.size(), 0.0);
  for (size_t i = 0; i < p.size(); ++i) r[i] = b[i] = -q[i];
  for (size_t e = 0; e < d.edges.size(); ++e) {
    const Index i = d.edges[e][0], j = d.edges[e][1];
    r[i] += c[e] * (p[i] - p[j]);
    r[j] -= c[e] * (p[i] - p[j]);
    if (!std::isnan(dirichlet[j])) b[i] -= c[e] * p[j];
    if (!std::isnan(dirichlet[i])) b[j] -= c[e] * p[i];
  }
  double rn = 0, bn = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (std::isnan(dirichlet[i])) {
      rn += r[i] * r[i];
      bn += b[i] * b[i];
    }
  return std::sqrt(rn / bn);
}

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0, scale = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(b[i]));
  }
  return worst / scale;
}

std::vector<LinearSolver> methods() {
  std::vector<LinearSolver> v{LinearSolver::Ldlt, LinearSolver::Cg};
  if (amg_built()) v.push_back(LinearSolver::Amg);
  return v;
}

// A random system on the mesh with a known solution: c_e in [0.5, 2], p* in [1, 2] everywhere,
// the nodes at x = 0 fixed to p*, and q = A p* at the free nodes.
struct Manufactured {
  std::vector<double> c, q, exact, dirichlet;
};
Manufactured manufactured(const TetMesh& m, const DualMesh& d, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uc(0.5, 2.0), up(1.0, 2.0);
  Manufactured s;
  for (size_t e = 0; e < d.edges.size(); ++e) s.c.push_back(uc(rng));
  for (size_t i = 0; i < m.points.size(); ++i) s.exact.push_back(up(rng));
  s.dirichlet.assign(m.points.size(), kNaN);
  for (size_t i = 0; i < m.points.size(); ++i)
    if (m.points[i].x == 0) s.dirichlet[i] = s.exact[i];
  s.q.assign(m.points.size(), 0.0);
  for (size_t e = 0; e < d.edges.size(); ++e) {
    const Index i = d.edges[e][0], j = d.edges[e][1];
    s.q[i] += s.c[e] * (s.exact[i] - s.exact[j]);
    s.q[j] -= s.c[e] * (s.exact[i] - s.exact[j]);
  }
  return s;
}

TEST(PressureSolver, LinearPressureBetweenDirichletEndsIsExactForEveryMethod) {
  // p = 3e5 at x = 0 and 1e5 at x = L, no flow through the other faces, K = diag(kh, kh, kv) by
  // horizontal layer (contrast 1000): the P1/CVFEM solution is the linear p(x) exactly (its flux
  // is along x, normal to every layer interface and side face).
  const int nx = 12, ny = 5, nz = 4;
  const TetMesh m = box_mesh(nx, ny, nz);
  const DualMesh d = build_dual_mesh(m);
  Permeability k;
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const double z = (m.points[m.tets[t][0]].z + m.points[m.tets[t][1]].z + m.points[m.tets[t][2]].z +
                      m.points[m.tets[t][3]].z) /
                     4;
    k.kh.push_back(std::pow(10.0, std::floor(z) - 1));
    k.kv.push_back(k.kh.back());
  }
  const std::vector<double> c = edge_transmissibility(m, d, k);
  auto exact = [&](const Vec3& x) { return 3e5 - 2e5 * x.x / nx; };
  std::vector<double> dirichlet(m.points.size(), kNaN), q(m.points.size(), 0.0), want;
  for (size_t i = 0; i < m.points.size(); ++i) {
    if (m.points[i].x == 0 || m.points[i].x == nx) dirichlet[i] = exact(m.points[i]);
    want.push_back(exact(m.points[i]));
  }
  for (const LinearSolver method : methods()) {
    PressureSolver ps(d, dirichlet);
    EXPECT_EQ(ps.unknowns(), static_cast<Index>(m.points.size() - 2 * (ny + 1) * (nz + 1)));
    ps.set_method(method);
    ps.set_tolerance(1e-12);
    std::vector<double> p(m.points.size(), kNaN);
    const PressureSolve s = ps.solve(c, q, p);
    EXPECT_LT(max_relative_difference(p, want), 1e-10) << to_string(method);
    EXPECT_LT(s.residual, 1e-12) << to_string(method);
    EXPECT_LT(relative_residual(d, dirichlet, c, q, p), 1e-11) << to_string(method);
    EXPECT_EQ(ps.method(), method);
    EXPECT_FALSE(ps.fallback_used());
  }
}

TEST(PressureSolver, EveryMethodFindsTheManufacturedSolution) {
  const TetMesh m = box_mesh(10, 6, 5);
  const DualMesh d = build_dual_mesh(m);
  const Manufactured s = manufactured(m, d, 11);
  std::vector<std::vector<double>> answers;
  for (const LinearSolver method : methods()) {
    PressureSolver ps(d, s.dirichlet);
    ps.set_method(method);
    ps.set_tolerance(1e-12);
    std::vector<double> p(m.points.size(), 0.0);
    const PressureSolve r = ps.solve(s.c, s.q, p);
    EXPECT_LT(max_relative_difference(p, s.exact), 1e-9) << to_string(method);
    EXPECT_LT(relative_residual(d, s.dirichlet, s.c, s.q, p), 1e-11) << to_string(method);
    EXPECT_LT(r.residual, 1e-11) << to_string(method);
    if (method == LinearSolver::Ldlt) {
      EXPECT_EQ(r.iterations, 0u);
    } else {
      EXPECT_GT(r.iterations, 0u) << to_string(method);
    }
    for (size_t i = 0; i < p.size(); ++i) {
      if (!std::isnan(s.dirichlet[i])) {
        EXPECT_EQ(p[i], s.dirichlet[i]);
      }
    }
    answers.push_back(p);
  }
  for (size_t a = 1; a < answers.size(); ++a)
    EXPECT_LT(max_relative_difference(answers[a], answers[0]), 1e-9) << to_string(methods()[a]);
}

TEST(PressureSolver, TheReusedPatternTakesNewCoefficientValues) {
  // One solver per method, a sequence of unrelated systems on the same mesh, each solution the
  // start of the next solve (as in a run): the symbolic analysis, incomplete Cholesky factor and
  // multigrid hierarchy of an earlier matrix must not leak into the answers.
  const TetMesh m = box_mesh(9, 7, 4);
  const DualMesh d = build_dual_mesh(m);
  const Manufactured first = manufactured(m, d, 1);
  for (const LinearSolver method : methods()) {
    PressureSolver ps(d, first.dirichlet);
    ps.set_method(method);
    ps.set_tolerance(1e-12);
    std::vector<double> p(m.points.size(), 0.0);
    for (unsigned seed : {1u, 2u, 3u, 1u, 4u}) {
      Manufactured s = manufactured(m, d, seed);
      // The fixed nodes keep the first system's values (they are referenced by the solver):
      // move the difference into q.
      for (size_t i = 0; i < s.exact.size(); ++i)
        if (!std::isnan(first.dirichlet[i])) s.exact[i] = first.dirichlet[i];
      std::fill(s.q.begin(), s.q.end(), 0.0);
      for (size_t e = 0; e < d.edges.size(); ++e) {
        const Index i = d.edges[e][0], j = d.edges[e][1];
        s.q[i] += s.c[e] * (s.exact[i] - s.exact[j]);
        s.q[j] -= s.c[e] * (s.exact[i] - s.exact[j]);
      }
      ps.solve(s.c, s.q, p);
      EXPECT_LT(max_relative_difference(p, s.exact), 1e-9) << to_string(method) << " system " << seed;
      EXPECT_LT(relative_residual(d, first.dirichlet, s.c, s.q, p), 1e-11) << to_string(method);
    }
  }
}

TEST(PressureSolver, ConjugateGradientsThatFailFallBackToTheDirectSolve) {
  // A tolerance CG cannot reach within its 20000 iterations: the direct factorisation answers.
  const TetMesh m = box_mesh(4, 3, 3);
  const DualMesh d = build_dual_mesh(m);
  const Manufactured s = manufactured(m, d, 5);
  PressureSolver ps(d, s.dirichlet);
  ps.set_method(LinearSolver::Cg);
  ps.set_tolerance(1e-300);
  std::vector<double> p(m.points.size(), 0.0);
  ps.solve(s.c, s.q, p);
  EXPECT_TRUE(ps.fallback_used());
  EXPECT_LT(max_relative_difference(p, s.exact), 1e-12);
}

TEST(PressureSolver, RejectsASystemWithoutAFixedNodeAndAnAbsentMethod) {
  const TetMesh m = box_mesh(2, 2, 2);
  const DualMesh d = build_dual_mesh(m);
  const std::vector<double> none(m.points.size(), kNaN);
  EXPECT_THROW(PressureSolver(d, none), InvalidInput);
  std::vector<double> one = none;
  one[0] = 1.0;
  PressureSolver ps(d, one);
  EXPECT_EQ(ps.unknowns(), static_cast<Index>(m.points.size() - 1));
  EXPECT_THROW(ps.set_method(LinearSolver::Auto), Error);
  if (!amg_built()) {
    EXPECT_THROW(ps.set_method(LinearSolver::Amg), Error);
  }
}

// Fixed pressure at x = 0.
std::vector<double> fixed_at_x0(const TetMesh& m) {
  std::vector<double> dirichlet(m.points.size(), kNaN);
  for (size_t i = 0; i < m.points.size(); ++i)
    if (m.points[i].x == 0) dirichlet[i] = 0.0;
  return dirichlet;
}

// The LDL^T factor of the system as Eigen computes it: nonzeros below the diagonal, and the sum
// of their squares per column.
std::pair<double, double> eigen_factor(const DualMesh& d, const std::vector<double>& dirichlet) {
  std::vector<Index> u(dirichlet.size(), kNone);
  Index n = 0;
  for (size_t i = 0; i < dirichlet.size(); ++i)
    if (std::isnan(dirichlet[i])) u[i] = n++;
  std::vector<Eigen::Triplet<double>> t;
  for (const auto& e : d.edges) {
    const Index a = u[e[0]], b = u[e[1]];
    if (a != kNone) t.emplace_back(a, a, 1.0);
    if (b != kNone) t.emplace_back(b, b, 1.0);
    if (a != kNone && b != kNone) {
      t.emplace_back(a, b, -0.5);
      t.emplace_back(b, a, -0.5);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  EXPECT_EQ(ldlt.info(), Eigen::Success);
  const Eigen::SparseMatrix<double>& L = ldlt.matrixL().nestedExpression();
  double nnz = 0, flops = 0;
  for (Eigen::Index j = 0; j < L.outerSize(); ++j) {
    const double c = L.outerIndexPtr()[j + 1] - L.outerIndexPtr()[j];
    nnz += c;
    flops += c * c;
  }
  return {nnz, flops};
}

TEST(PressureSolver, TheFactorEstimateIsEigensFactor) {
  for (const TetMesh& m : {box_mesh(30, 20, 1), box_mesh(12, 10, 8)}) {
    const DualMesh d = build_dual_mesh(m);
    const std::vector<double> dirichlet = fixed_at_x0(m);
    const PressureStructure s = PressureSolver(d, dirichlet).analyse_structure();
    ASSERT_TRUE(s.analysed);
    const auto [nnz, flops] = eigen_factor(d, dirichlet);
    EXPECT_EQ(s.factor_nonzeros, nnz);
    EXPECT_EQ(s.factor_flops, flops);
    // The matrix: the diagonal and two entries per edge between free nodes.
    size_t free_edges = 0;
    for (const auto& e : d.edges) free_edges += std::isnan(dirichlet[e[0]]) && std::isnan(dirichlet[e[1]]);
    EXPECT_EQ(s.nonzeros, static_cast<size_t>(s.unknowns) + 2 * free_edges);
  }
}

TEST(PressureSolver, AutoTakesLdltForASlabAndCgForABlockOfTheSameSize) {
  // About 18k unknowns each: a slab one cell thick (the fill of a 2D mesh) and a cube (3D fill).
  const TetMesh slab = box_mesh(150, 60, 1), block = box_mesh(26, 26, 26);
  const DualMesh ds = build_dual_mesh(slab), db = build_dual_mesh(block);
  const std::vector<double> fs = fixed_at_x0(slab), fb = fixed_at_x0(block);
  const PressureStructure s = PressureSolver(ds, fs).analyse_structure();
  const PressureStructure b = PressureSolver(db, fb).analyse_structure();
  ASSERT_TRUE(s.analysed && b.analysed);
  EXPECT_LT(s.factor_flops, kDirectMaxFlopsPerNonzero * s.nonzeros);
  EXPECT_GT(b.factor_flops, kDirectMaxFlopsPerNonzero * b.nonzeros);
  for (const bool amg : {false, true}) {
    EXPECT_EQ(choose_linear_solver(s, amg).solver, LinearSolver::Ldlt);
    EXPECT_EQ(choose_linear_solver(b, amg).solver, LinearSolver::Cg);
  }
  // The same inputs, the same choice: a second solver on the same mesh has the same structure.
  const PressureStructure s2 = PressureSolver(ds, fs).analyse_structure();
  EXPECT_EQ(s2.factor_flops, s.factor_flops);
  EXPECT_EQ(s2.factor_nonzeros, s.factor_nonzeros);
  EXPECT_EQ(choose_linear_solver(s2, true).reason, choose_linear_solver(s, true).reason);
}

TEST(PressureSolver, AutoGoesIterativeAboveTheDirectLimit) {
  // A slab with cheap fill, but more than kDirectMaxUnknowns unknowns: not analysed, iterative.
  const TetMesh slab = box_mesh(250, 130, 1);
  const DualMesh d = build_dual_mesh(slab);
  const std::vector<double> fixed = fixed_at_x0(slab);
  const PressureStructure s = PressureSolver(d, fixed).analyse_structure();
  ASSERT_GT(s.unknowns, kDirectMaxUnknowns);
  EXPECT_FALSE(s.analysed);
  EXPECT_EQ(choose_linear_solver(s, true).solver, LinearSolver::Amg);
  EXPECT_EQ(choose_linear_solver(s, false).solver, LinearSolver::Cg);
  // At the limit the structure decides.
  PressureStructure at = s;
  at.unknowns = kDirectMaxUnknowns;
  at.analysed = true;
  at.factor_flops = kDirectMaxFlopsPerNonzero * at.nonzeros;
  EXPECT_EQ(choose_linear_solver(at, true).solver, LinearSolver::Ldlt);
  at.factor_flops *= 1.01;
  EXPECT_EQ(choose_linear_solver(at, true).solver, LinearSolver::Cg);
}

TEST(LinearSolverNames, RoundTripAndRejectOthers) {
  for (const LinearSolver s : {LinearSolver::Auto, LinearSolver::Ldlt, LinearSolver::Cg, LinearSolver::Amg})
    EXPECT_EQ(parse_linear_solver(to_string(s)), s);
  EXPECT_EQ(to_string(LinearSolver::Ldlt), "ldlt");
  EXPECT_EQ(parse_linear_solver("amg"), LinearSolver::Amg);
  EXPECT_THROW(parse_linear_solver("hypre"), InvalidInput);
  EXPECT_THROW(parse_linear_solver("LDLT"), InvalidInput);
}

}  // namespace
}  // namespace sbrm
