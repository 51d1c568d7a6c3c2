#pragma once
// Conjugate gradients preconditioned by algebraic multigrid (hypre's BoomerAMG), for the
// symmetric positive definite pressure systems of the CVFEM solver.
//
// Why hypre: BoomerAMG is the reference parallel AMG, Debian packages it (libhypre-dev), and on
// the ~1M-tet pressure system it solves in a fraction of the time of CG with incomplete Cholesky
// (figures in test/bench/pressure_bench.cpp). hypre needs MPI; a single process runs as an MPI
// singleton (MPI_Init is called on first use when the program has not called it).
//
// The matrix is given in compressed sparse row form; its pattern is fixed by the first set_matrix
// call and later calls only change the values (in place, so a multigrid hierarchy set up for an
// earlier matrix keeps serving as the preconditioner until refresh() is called).

#include <cstddef>
#include <memory>
#include <vector>

namespace sbrm {

/// BoomerAMG settings (hypre's numbering; see hypre's reference manual, BoomerAMGSet*).
struct AmgOptions {
  int coarsen_type = 10;          ///< 10 = HMIS, 8 = PMIS
  int interp_type = 6;            ///< 6 = extended+i, 8 = standard, 13 = FF1
  int p_max_elements = 4;         ///< interpolation truncated to this many entries per row
  double strong_threshold = 0.5;  ///< 0.5 is hypre's advice for 3D
  int aggressive_levels = 1;      ///< levels of aggressive coarsening
  int relax_type = 8;             ///< 8 = l1 symmetric Gauss-Seidel, 18 = l1 Jacobi
};

class AmgCg {
 public:
  explicit AmgCg(const AmgOptions& options = {});
  ~AmgCg();
  AmgCg(const AmgCg&) = delete;
  AmgCg& operator=(const AmgCg&) = delete;

  /// Row pointers (n + 1), column indices and values of a symmetric matrix (both triangles).
  void set_matrix(int n, const int* row_start, const int* columns, const double* values);
  /// Rebuilds the multigrid hierarchy from the current matrix.
  void refresh();
  /// Solves A x = b to the relative residual `tol` (2-norm), x holding the initial guess;
  /// returns the iteration count. Throws NotConverged when CG fails to reach the tolerance.
  std::size_t solve(const double* b, double* x, double tol, std::size_t max_iterations = 1000);

  double setup_seconds() const { return setup_s_; }  ///< of the last refresh()
  bool ready() const { return ready_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  AmgOptions options_;
  double setup_s_ = 0;
  bool ready_ = false;
};

}  // namespace sbrm
