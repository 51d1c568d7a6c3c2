#pragma once
/// \file pressure_solver.hpp
/// The pressure system of the CVFEM solver: sum_j c_e (p_i - p_j) = q_i on the free nodes (those
/// without a fixed pressure), one coefficient c_e per dual-mesh edge e = (i, j), the fixed
/// (Dirichlet) values moved to the right-hand side. With c_e > 0 the matrix is symmetric positive
/// definite. Its sparsity pattern is built once from the edges and each solve only writes new
/// values into it, so the symbolic analysis of LDL^T, the incomplete Cholesky factor of CG and the
/// BoomerAMG hierarchy can serve the later systems of a run (the mobilities change, the mesh not).

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/vec3.hpp"
#include "solver/dual_mesh.hpp"

namespace sbrm {

/// The linear solver of the pressure systems (the model's simulation.linear_solver).
enum class LinearSolver {
  Auto,  ///< chosen by run_impes from the system's size and structure (impes.hpp)
  Ldlt,  ///< Eigen SimplicialLDLT: direct, the symbolic analysis done once
  Cg,    ///< Eigen ConjugateGradient preconditioned by IncompleteCholesky
  Amg,   ///< CG preconditioned by hypre's BoomerAMG (only where sbrm is built with hypre)
};

/// "auto", "ldlt", "cg", "amg": the names in the model file and in report.json.
std::string_view to_string(LinearSolver solver);
/// The inverse of to_string; throws Error naming the valid choices for any other name.
LinearSolver parse_linear_solver(std::string_view name);
/// Whether this sbrm has BoomerAMG (built with hypre, SBRM_WITH_HYPRE).
bool amg_built();

/// Outcome of one pressure solve.
struct PressureSolve {
  double residual = 0;    ///< true relative residual |A x - b| / |b| of the solution
  size_t iterations = 0;  ///< CG iterations (0 for LDLT)
};

class PressureSolver {
 public:
  /// The system on the edges of `dual`; `dirichlet` per node: the fixed pressure, NaN where free.
  /// Both are referenced, not copied. Throws Error when no node is fixed (the pressure would be
  /// defined up to a constant only).
  PressureSolver(const DualMesh& dual, const std::vector<double>& dirichlet);
  ~PressureSolver();
  PressureSolver(const PressureSolver&) = delete;
  PressureSolver& operator=(const PressureSolver&) = delete;

  /// Ldlt, Cg (the default) or Amg; Auto is resolved by the caller. Amg throws Error where hypre
  /// is not built in.
  void set_method(LinearSolver method);
  LinearSolver method() const;
  /// Relative residual at which CG and BoomerAMG-CG stop (default 1e-10).
  void set_tolerance(double relative_residual);

  /// Solves the system with `c` per edge and `q` per node (the entries at fixed nodes are not
  /// used). On entry `p` (per node) holds the initial guess of the iterative methods at the free
  /// nodes (0 where not finite); on return the solution, with the fixed values at the fixed nodes.
  /// The preconditioners of the iterative methods are rebuilt on the first solve, every 20 solves
  /// and when the iteration count has doubled since; in between the one of an earlier matrix
  /// serves. Where CG fails (a matrix that is no M-matrix can defeat it) a direct factorisation
  /// solves instead (fallback_used()). Throws NotConverged when the system cannot be solved.
  PressureSolve solve(const std::vector<double>& c, const std::vector<double>& q, std::vector<double>& p);

  Index unknowns() const;      ///< the free nodes
  bool fallback_used() const;  ///< LDL^T solved where CG failed, at least once
  /// The method in words, e.g. "Eigen SimplicialLDLT (symbolic analysis reused)".
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sbrm
