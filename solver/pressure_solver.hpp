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

/// The structure of a pressure system, as the auto choice reads it.
struct PressureStructure {
  Index unknowns = 0;     ///< free nodes
  size_t nonzeros = 0;    ///< of the matrix: the diagonal and both triangles
  bool analysed = false;  ///< the factor below was estimated (only up to kDirectMaxUnknowns)
  /// Nonzeros below the diagonal of the LDL^T factor L, in the fill-reducing order Eigen's
  /// SimplicialLDLT uses (approximate minimum degree), from the elimination tree: exact, and
  /// without factorising.
  double factor_nonzeros = 0;
  /// sum_j c_j^2, c_j the nonzeros of column j of L below the diagonal: the flops of one
  /// numerical factorisation (column j updates c_j (c_j + 1) / 2 entries, a multiply-add each).
  double factor_flops = 0;
};

/// "auto" (simulation.linear_solver): the method from the system's size and structure, the same
/// on every machine.
///   - up to kDirectMaxUnknowns unknowns, LDLT where its factorisation costs at most
///     kDirectMaxFlopsPerNonzero flops per matrix nonzero (factor_flops / nonzeros), else CG+IC.
///     One CG+IC iteration costs a few flops per nonzero and these systems take hundreds of
///     iterations, so the budget is about one iterative solve; LDLT's factor is refreshed at every
///     solve, its analysis is not. Slab-like meshes (a few nodes across their thickness) have
///     the fill of a 2D mesh (factorisation work O(n^1.5) under nested dissection) and pass; 3D
///     meshes (O(n^2)) do not. Measured: on the 30k-node Buckley-Leverett slab (1 m mesh) 509
///     flops per nonzero, LDLT 81 ms against CG+IC 420 ms; on the 18k-node paper mesh 5084,
///     LDLT 0.53 s against CG+IC 0.14 s.
///   - above kDirectMaxUnknowns, BoomerAMG-CG where hypre is built in (amg), else CG+IC; the factor
///     is not estimated (measured at 206k unknowns: LDLT 767 s, CG+IC 6 s).
/// The reason names the figures that decided.
struct LinearSolverChoice {
  LinearSolver solver = LinearSolver::Cg;  ///< Ldlt, Cg or Amg
  std::string reason;
};
inline constexpr Index kDirectMaxUnknowns = 60000;
inline constexpr double kDirectMaxFlopsPerNonzero = 1000;
LinearSolverChoice choose_linear_solver(const PressureStructure& structure, bool amg);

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

  Index unknowns() const;  ///< the free nodes
  /// The structure of the system for choose_linear_solver (the factor estimated only up to
  /// kDirectMaxUnknowns unknowns; it takes about as long as LDLT's own analysis).
  PressureStructure analyse_structure() const;
  bool fallback_used() const;  ///< LDL^T solved where CG failed, at least once
  /// The method in words, e.g. "Eigen SimplicialLDLT (symbolic analysis reused)".
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sbrm
