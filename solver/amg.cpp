#include "solver/amg.hpp"

#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <fmt/format.h>
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace sbrm {
namespace {

// MPI and hypre are started once per process, on first use, and stopped at exit when we started them.
struct Runtime {
  bool we_started_mpi = false;
  Runtime() {
    int on = 0;
    MPI_Initialized(&on);
    if (!on) {
      int provided = 0;
      if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        throw Error("MPI could not be started for hypre's algebraic multigrid");
      we_started_mpi = true;
    }
    HYPRE_Init();
  }
  ~Runtime() {
    HYPRE_Finalize();
    int done = 0;
    MPI_Finalized(&done);
    if (we_started_mpi && !done) MPI_Finalize();
  }
};

void runtime() { static Runtime r; }

// PCG calls the preconditioner's setup on every PCG setup; the hierarchy is built by refresh().
HYPRE_Int no_setup(HYPRE_Solver, HYPRE_Matrix, HYPRE_Vector, HYPRE_Vector) { return 0; }

void check(HYPRE_Int code, const char* what) {
  if (code != 0 && !HYPRE_CheckError(code, HYPRE_ERROR_CONV)) {
    char msg[256] = {};
    HYPRE_DescribeError(code, msg);
    HYPRE_ClearAllErrors();
    throw Error(fmt::format("hypre failed in {}: {}", what, msg));
  }
}

}  // namespace

struct AmgCg::Impl {
  int n = 0;
  // A: the matrix CG iterates with (updated by every set_matrix); A_amg: the copy the hierarchy was
  // built from (updated by refresh). The V-cycle of A_amg is a fixed symmetric positive definite
  // operator, so it stays a valid CG preconditioner for a later A (a V-cycle set up for A_amg but
  // smoothing with A's new values would not be: its smoother weights belong to the old values).
  HYPRE_IJMatrix A = nullptr, A_amg = nullptr;
  HYPRE_IJVector b = nullptr, x = nullptr;
  HYPRE_ParCSRMatrix pA = nullptr, pA_amg = nullptr;
  HYPRE_ParVector pb = nullptr, px = nullptr;
  HYPRE_Solver pcg = nullptr, amg = nullptr;
  std::vector<HYPRE_Int> rows, ncols, index, columns;
  std::vector<double> values;

  static HYPRE_Int v_cycle(HYPRE_Solver self, HYPRE_Matrix, HYPRE_Vector b, HYPRE_Vector x) {
    const Impl& m = *reinterpret_cast<const Impl*>(self);
    return HYPRE_BoomerAMGSolve(m.amg, m.pA_amg, reinterpret_cast<HYPRE_ParVector>(b),
                                reinterpret_cast<HYPRE_ParVector>(x));
  }

  // The true relative residual |b - A x| / |b| of the current matrix.
  double residual(const double* rhs, const double* sol) const {
    double rr = 0, bb = 0;
    HYPRE_Int k = 0;
    for (int i = 0; i < n; ++i) {
      double r = rhs[i];
      for (const HYPRE_Int end = k + ncols[i]; k < end; ++k) r -= values[k] * sol[columns[k]];
      rr += r * r;
      bb += rhs[i] * rhs[i];
    }
    return bb > 0 ? std::sqrt(rr / bb) : std::sqrt(rr);
  }

  HYPRE_IJMatrix create() const {
    HYPRE_IJMatrix M = nullptr;
    check(HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &M), "IJMatrixCreate");
    check(HYPRE_IJMatrixSetObjectType(M, HYPRE_PARCSR), "IJMatrixSetObjectType");
    check(HYPRE_IJMatrixSetRowSizes(M, ncols.data()), "IJMatrixSetRowSizes");
    check(HYPRE_IJMatrixInitialize(M), "IJMatrixInitialize");
    return M;
  }
  // On an assembled matrix the values are overwritten in place (same pattern, same object).
  void fill(HYPRE_IJMatrix M, HYPRE_ParCSRMatrix& pM) {
    check(HYPRE_IJMatrixSetValues(M, n, ncols.data(), rows.data(), columns.data(), values.data()),
          "IJMatrixSetValues");
    check(HYPRE_IJMatrixAssemble(M), "IJMatrixAssemble");
    HYPRE_IJMatrixGetObject(M, reinterpret_cast<void**>(&pM));
  }

  ~Impl() {
    if (pcg) HYPRE_ParCSRPCGDestroy(pcg);
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    if (A) HYPRE_IJMatrixDestroy(A);
    if (A_amg) HYPRE_IJMatrixDestroy(A_amg);
    if (b) HYPRE_IJVectorDestroy(b);
    if (x) HYPRE_IJVectorDestroy(x);
  }

  void vectors() {
    for (HYPRE_IJVector* v : {&b, &x}) {
      check(HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, v), "IJVectorCreate");
      check(HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR), "IJVectorSetObjectType");
      check(HYPRE_IJVectorInitialize(*v), "IJVectorInitialize");
      std::vector<double> zero(n, 0.0);
      check(HYPRE_IJVectorSetValues(*v, n, index.data(), zero.data()), "IJVectorSetValues");
      check(HYPRE_IJVectorAssemble(*v), "IJVectorAssemble");
    }
    HYPRE_IJVectorGetObject(b, reinterpret_cast<void**>(&pb));
    HYPRE_IJVectorGetObject(x, reinterpret_cast<void**>(&px));
  }
};

AmgCg::AmgCg(const AmgOptions& options) : impl_(std::make_unique<Impl>()), options_(options) { runtime(); }
AmgCg::~AmgCg() = default;

void AmgCg::set_matrix(int n, const int* row_start, const int* columns, const double* values) {
  Impl& m = *impl_;
  if (!m.A) {
    SBRM_REQUIRE(n > 0, "the multigrid solver needs a non-empty system");
    m.n = n;
    m.rows.resize(n);
    m.ncols.resize(n);
    m.index.resize(n);
    std::iota(m.rows.begin(), m.rows.end(), 0);
    std::iota(m.index.begin(), m.index.end(), 0);
    for (int i = 0; i < n; ++i) m.ncols[i] = row_start[i + 1] - row_start[i];
    m.columns.assign(columns, columns + row_start[n]);
    m.A = m.create();
    m.vectors();
  }
  SBRM_REQUIRE(n == m.n && static_cast<size_t>(row_start[n]) == m.columns.size(),
               "the multigrid solver's matrix changed its pattern");
  m.values.assign(values, values + row_start[n]);
  m.fill(m.A, m.pA);
}

void AmgCg::refresh() {
  Impl& m = *impl_;
  SBRM_CHECK(m.A, "set_matrix must come before refresh");
  const auto t0 = std::chrono::steady_clock::now();
  if (!m.A_amg) m.A_amg = m.create();
  m.fill(m.A_amg, m.pA_amg);
  if (m.amg) HYPRE_BoomerAMGDestroy(m.amg);
  check(HYPRE_BoomerAMGCreate(&m.amg), "BoomerAMGCreate");
  // One V-cycle as a preconditioner; the settings recommended for 3D unstructured problems:
  // HMIS coarsening, extended+i interpolation truncated to 4 entries, strength 0.5, l1 symmetric
  // Gauss-Seidel smoothing (keeps the preconditioner symmetric, as CG needs).
  HYPRE_BoomerAMGSetMaxIter(m.amg, 1);
  HYPRE_BoomerAMGSetTol(m.amg, 0.0);
  HYPRE_BoomerAMGSetPrintLevel(m.amg, 0);
  HYPRE_BoomerAMGSetCoarsenType(m.amg, options_.coarsen_type);
  HYPRE_BoomerAMGSetInterpType(m.amg, options_.interp_type);
  HYPRE_BoomerAMGSetPMaxElmts(m.amg, options_.p_max_elements);
  HYPRE_BoomerAMGSetStrongThreshold(m.amg, options_.strong_threshold);
  HYPRE_BoomerAMGSetAggNumLevels(m.amg, options_.aggressive_levels);
  HYPRE_BoomerAMGSetRelaxType(m.amg, options_.relax_type);
  HYPRE_BoomerAMGSetNumSweeps(m.amg, 1);
  check(HYPRE_BoomerAMGSetup(m.amg, m.pA_amg, m.pb, m.px), "BoomerAMGSetup");
  if (!m.pcg) {
    check(HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &m.pcg), "PCGCreate");
    HYPRE_PCGSetTwoNorm(m.pcg, 1);
    HYPRE_PCGSetPrintLevel(m.pcg, 0);
  }
  // PCG hands its own matrix to the preconditioner, and BoomerAMGSolve would smooth with it on the
  // finest level; v_cycle() applies the hierarchy with the matrix it was built from instead.
  HYPRE_PCGSetPrecond(m.pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(Impl::v_cycle),
                      reinterpret_cast<HYPRE_PtrToSolverFcn>(no_setup), reinterpret_cast<HYPRE_Solver>(&m));
  check(HYPRE_ParCSRPCGSetup(m.pcg, m.pA, m.pb, m.px), "PCGSetup");
  setup_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ready_ = true;
}

std::size_t AmgCg::solve(const double* b, double* x, double tol, std::size_t max_iterations) {
  Impl& m = *impl_;
  if (!ready_) refresh();
  check(HYPRE_IJVectorSetValues(m.b, m.n, m.index.data(), b), "IJVectorSetValues");
  HYPRE_PCGSetTol(m.pcg, tol);
  // hypre stops on its recursive residual (or on a breakdown); the verdict is the true residual.
  // Where the two have drifted apart, CG restarts from its last iterate (at most three times).
  std::size_t iterations = 0;
  double residual = INFINITY;
  for (int attempt = 0; attempt < 4 && !(residual <= tol) && iterations < max_iterations; ++attempt) {
    check(HYPRE_IJVectorSetValues(m.x, m.n, m.index.data(), x), "IJVectorSetValues");
    HYPRE_PCGSetMaxIter(m.pcg, static_cast<HYPRE_Int>(max_iterations - iterations));
    const HYPRE_Int code = HYPRE_ParCSRPCGSolve(m.pcg, m.pA, m.pb, m.px);
    if (code != 0) HYPRE_ClearAllErrors();
    HYPRE_Int it = 0;
    HYPRE_PCGGetNumIterations(m.pcg, &it);
    iterations += static_cast<std::size_t>(it);
    check(HYPRE_IJVectorGetValues(m.x, m.n, m.index.data(), x), "IJVectorGetValues");
    residual = m.residual(b, x);
  }
  if (!(residual <= tol))
    throw NotConverged(
        fmt::format("multigrid-preconditioned CG reached a relative residual of {:.3g} after {} "
                    "iterations (asked: {:.3g})",
                    residual, iterations, tol));
  return iterations;
}

}  // namespace sbrm
