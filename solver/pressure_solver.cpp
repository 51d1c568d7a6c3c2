#include "solver/pressure_solver.hpp"

#include <fmt/format.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/error.hpp"
#ifdef SBRM_WITH_HYPRE
#include "solver/amg.hpp"
#endif

namespace sbrm {

std::string_view to_string(LinearSolver solver) {
  switch (solver) {
    case LinearSolver::Ldlt:
      return "ldlt";
    case LinearSolver::Cg:
      return "cg";
    case LinearSolver::Amg:
      return "amg";
    case LinearSolver::Auto:
      break;
  }
  return "auto";
}

LinearSolver parse_linear_solver(std::string_view name) {
  for (const LinearSolver s : {LinearSolver::Auto, LinearSolver::Ldlt, LinearSolver::Cg, LinearSolver::Amg})
    if (name == to_string(s)) return s;
  throw InvalidInput(fmt::format(
      "linear solver '{}' is not one of auto | amg | cg | ldlt (simulation.linear_solver)", name));
}

bool amg_built() {
#ifdef SBRM_WITH_HYPRE
  return true;
#else
  return false;
#endif
}

LinearSolverChoice choose_linear_solver(const PressureStructure& s, bool amg) {
  if (s.unknowns > kDirectMaxUnknowns || !s.analysed) {
    if (amg)
      return {LinearSolver::Amg,
              fmt::format("{} unknowns, more than {}: BoomerAMG-CG", s.unknowns, kDirectMaxUnknowns)};
    return {LinearSolver::Cg,
            fmt::format("{} unknowns, more than {}, and no hypre in this build: CG + incomplete Cholesky",
                        s.unknowns, kDirectMaxUnknowns)};
  }
  const double per_nonzero = s.nonzeros > 0 ? s.factor_flops / static_cast<double>(s.nonzeros) : 0.0;
  const std::string figures = fmt::format(
      "{} unknowns (at most {}), an LDL^T factor of {:.3g} nonzeros and {:.3g} flops, {:.0f} per "
      "matrix nonzero",
      s.unknowns, kDirectMaxUnknowns, s.factor_nonzeros, s.factor_flops, per_nonzero);
  if (per_nonzero <= kDirectMaxFlopsPerNonzero)
    return {LinearSolver::Ldlt,
            fmt::format("{} (at most {:.0f}): the fill is cheap, LDLT", figures, kDirectMaxFlopsPerNonzero)};
  return {LinearSolver::Cg,
          fmt::format("{} (more than {:.0f}): the fill of a 3D mesh, CG + incomplete Cholesky", figures,
                      kDirectMaxFlopsPerNonzero)};
}

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

const char* method_name(LinearSolver m) {
  switch (m) {
    case LinearSolver::Ldlt:
      return "Eigen SimplicialLDLT (symbolic analysis reused)";
    case LinearSolver::Amg:
      return "hypre BoomerAMG-preconditioned CG";
    case LinearSolver::Cg:
    case LinearSolver::Auto:
      break;
  }
  return "Eigen ConjugateGradient + IncompleteCholesky";
}

}  // namespace

struct PressureSolver::Impl {
  Impl(const DualMesh& d, const std::vector<double>& dirichlet);
  void assemble(const std::vector<double>& c, const std::vector<double>& q, Eigen::VectorXd& rhs);
  PressureSolve solve_ldlt(const Eigen::VectorXd& rhs, std::vector<double>& p);
  PressureSolve solve_iterative(const Eigen::VectorXd& rhs, std::vector<double>& p);
  PressureSolve solve_cg(const Eigen::VectorXd& rhs, Eigen::VectorXd& x, bool rebuild);
  // Writes the solution into p (the fixed values at the Dirichlet nodes); the true relative residual.
  double finish(const Eigen::VectorXd& x, const Eigen::VectorXd& rhs, std::vector<double>& p) const;

  const DualMesh& d_;
  const std::vector<double>& dir_;
  std::vector<Index> unknown_;
  Index n_ = 0;
  SparseMatrix A_;
  std::vector<double*> diag_;
  std::vector<std::array<double*, 2>> off_;
  double tol_ = 1e-10;
  bool fallback_used_ = false;
  Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>> cg_;
  bool precond_ready_ = false;
  LinearSolver method_ = LinearSolver::Cg;
  bool ldlt_analyzed_ = false;
#ifdef SBRM_WITH_HYPRE
  std::unique_ptr<AmgCg> amg_;
#endif
  Eigen::SimplicialLDLT<SparseMatrix> ldlt_;
  size_t solves_since_factor_ = 0, last_iterations_ = 0, factor_iterations_ = 0;
};

PressureSolver::Impl::Impl(const DualMesh& d, const std::vector<double>& dirichlet) : d_(d), dir_(dirichlet) {
  const size_t np = dirichlet.size();
  unknown_.assign(np, kNone);
  for (size_t i = 0; i < np; ++i)
    if (std::isnan(dirichlet[i])) unknown_[i] = n_++;
  SBRM_REQUIRE(n_ < static_cast<Index>(np),
               "the pressure needs at least one fixed (Dirichlet) node: a well or an outlet");
  std::vector<Eigen::Triplet<double>> trip;
  for (size_t i = 0; i < np; ++i)
    if (unknown_[i] != kNone) trip.emplace_back(unknown_[i], unknown_[i], 1.0);
  for (const auto& e : d.edges) {
    const Index a = unknown_[e[0]], b = unknown_[e[1]];
    if (a != kNone && b != kNone) {
      trip.emplace_back(a, b, 1.0);
      trip.emplace_back(b, a, 1.0);
    }
  }
  A_.resize(n_, n_);
  A_.setFromTriplets(trip.begin(), trip.end());
  A_.makeCompressed();
  diag_.resize(n_);
  for (Index i = 0; i < n_; ++i) diag_[i] = &A_.coeffRef(i, i);
  off_.resize(d.edges.size(), {nullptr, nullptr});
  for (size_t e = 0; e < d.edges.size(); ++e) {
    const Index a = unknown_[d.edges[e][0]], b = unknown_[d.edges[e][1]];
    if (a != kNone && b != kNone) off_[e] = {&A_.coeffRef(a, b), &A_.coeffRef(b, a)};
  }
}

// The matrix values and the right-hand side of sum_j c_ij (p_i - p_j) = q_i on the free nodes.
void PressureSolver::Impl::assemble(const std::vector<double>& c, const std::vector<double>& q,
                                    Eigen::VectorXd& rhs) {
  for (Index i = 0; i < n_; ++i) *diag_[i] = 0;
  rhs = Eigen::VectorXd::Zero(n_);
  for (size_t i = 0; i < unknown_.size(); ++i)
    if (unknown_[i] != kNone) rhs[unknown_[i]] += q[i];
  for (size_t e = 0; e < d_.edges.size(); ++e) {
    const Index i = d_.edges[e][0], j = d_.edges[e][1];
    const Index a = unknown_[i], b = unknown_[j];
    if (a != kNone) *diag_[a] += c[e];
    if (b != kNone) *diag_[b] += c[e];
    if (a != kNone && b != kNone) {
      *off_[e][0] = -c[e];
      *off_[e][1] = -c[e];
    } else if (a != kNone) {
      rhs[a] += c[e] * dir_[j];
    } else if (b != kNone) {
      rhs[b] += c[e] * dir_[i];
    }
  }
}

// Direct LDL^T with the symbolic analysis done once (the pattern never changes).
PressureSolve PressureSolver::Impl::solve_ldlt(const Eigen::VectorXd& rhs, std::vector<double>& p) {
  if (!ldlt_analyzed_) {
    ldlt_.analyzePattern(A_);
    ldlt_analyzed_ = true;
  }
  ldlt_.factorize(A_);
  if (ldlt_.info() != Eigen::Success)
    throw NotConverged("the LDL^T factorisation of the pressure matrix failed");
  const Eigen::VectorXd x = ldlt_.solve(rhs);
  return {finish(x, rhs, p), 0};
}

PressureSolve PressureSolver::Impl::solve_iterative(const Eigen::VectorXd& rhs, std::vector<double>& p) {
  Eigen::VectorXd x(n_);
  for (size_t i = 0; i < unknown_.size(); ++i)
    if (unknown_[i] != kNone) x[unknown_[i]] = std::isfinite(p[i]) ? p[i] : 0.0;
  // Both iterative methods keep their preconditioner (incomplete Cholesky factor, multigrid
  // hierarchy) for later matrices: it is rebuilt on the first solve, every 20 solves, and when
  // the iteration count has doubled since it was built; in between the preconditioner of a
  // nearby matrix serves (the pattern is the same, only the mobilities change).
  const bool rebuild =
      !precond_ready_ || solves_since_factor_ >= 20 || last_iterations_ > 2 * factor_iterations_ + 10;
  if (rebuild) {
    solves_since_factor_ = 0;
    factor_iterations_ = 0;
  }
  PressureSolve s;
#ifdef SBRM_WITH_HYPRE
  if (method_ == LinearSolver::Amg) {
    if (!amg_) amg_ = std::make_unique<AmgCg>();
    amg_->set_matrix(static_cast<int>(n_), A_.outerIndexPtr(), A_.innerIndexPtr(),
                     A_.valuePtr());  // symmetric: CSC = CSR
    if (rebuild) amg_->refresh();
    precond_ready_ = true;
    ++solves_since_factor_;
    s.iterations = amg_->solve(rhs.data(), x.data(), tol_);
    last_iterations_ = s.iterations;
    if (factor_iterations_ == 0) factor_iterations_ = s.iterations;
    s.residual = finish(x, rhs, p);
    return s;
  }
#endif
  s = solve_cg(rhs, x, rebuild);
  s.residual = finish(x, rhs, p);
  return s;
}

PressureSolve PressureSolver::Impl::solve_cg(const Eigen::VectorXd& rhs, Eigen::VectorXd& x, bool rebuild) {
  if (rebuild) {
    cg_.setTolerance(tol_);
    cg_.setMaxIterations(20000);
    cg_.compute(A_);
    precond_ready_ = true;
  }
  ++solves_since_factor_;
  const Eigen::VectorXd x0 = x;
  x = cg_.solveWithGuess(rhs, x0);
  PressureSolve s;
  s.iterations = static_cast<size_t>(cg_.iterations());
  last_iterations_ = s.iterations;
  if (factor_iterations_ == 0) factor_iterations_ = s.iterations;
  if (cg_.info() != Eigen::Success) {
    // Not an M-matrix (wrong-sign edges) can defeat CG: fall back to a direct factorisation.
    Eigen::SimplicialLDLT<SparseMatrix> ldlt(A_);
    if (ldlt.info() != Eigen::Success)
      throw NotConverged("the pressure system could not be solved (CG and LDLT failed)");
    x = ldlt.solve(rhs);
    fallback_used_ = true;
  }
  return s;
}

double PressureSolver::Impl::finish(const Eigen::VectorXd& x, const Eigen::VectorXd& rhs,
                                    std::vector<double>& p) const {
  for (size_t i = 0; i < unknown_.size(); ++i) p[i] = unknown_[i] != kNone ? x[unknown_[i]] : dir_[i];
  const double bn = rhs.norm(), rn = (A_ * x - rhs).norm();
  return bn > 0 ? rn / bn : rn;
}

PressureSolver::PressureSolver(const DualMesh& dual, const std::vector<double>& dirichlet)
    : impl_(std::make_unique<Impl>(dual, dirichlet)) {}

PressureSolver::~PressureSolver() = default;

void PressureSolver::set_method(LinearSolver method) {
  SBRM_CHECK(method != LinearSolver::Auto, "the auto linear solver is resolved before the pressure solver");
  if (method == LinearSolver::Amg && !amg_built())
    throw Error(
        "simulation.linear_solver: 'amg' needs hypre, and this sbrm was built without it "
        "(install libhypre-dev and rebuild; or choose auto, cg or ldlt)");
  if (method != impl_->method_) impl_->precond_ready_ = false;
  impl_->method_ = method;
}

LinearSolver PressureSolver::method() const { return impl_->method_; }

void PressureSolver::set_tolerance(double relative_residual) { impl_->tol_ = relative_residual; }

PressureSolve PressureSolver::solve(const std::vector<double>& c, const std::vector<double>& q,
                                    std::vector<double>& p) {
  Eigen::VectorXd rhs;
  impl_->assemble(c, q, rhs);
  if (impl_->method_ == LinearSolver::Ldlt) return impl_->solve_ldlt(rhs, p);
  return impl_->solve_iterative(rhs, p);
}

Index PressureSolver::unknowns() const { return impl_->n_; }

PressureStructure PressureSolver::analyse_structure() const {
  const SparseMatrix& A = impl_->A_;
  const Index n = impl_->n_;
  PressureStructure s;
  s.unknowns = n;
  s.nonzeros = static_cast<size_t>(A.nonZeros());
  if (n > kDirectMaxUnknowns) return s;
  // The order of SimplicialLDLT::analyzePattern: AMD on the symmetric pattern, then the upper
  // triangle of the permuted matrix.
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> pinv;
  {
    const SparseMatrix full = A.selfadjointView<Eigen::Lower>();
    Eigen::AMDOrdering<int> amd;
    amd(full, pinv);
  }
  SparseMatrix ap(n, n);
  ap.selfadjointView<Eigen::Upper>() = A.selfadjointView<Eigen::Lower>().twistedBy(pinv.inverse());
  // Column counts of L from the elimination tree (Davis's LDL symbolic step, as Eigen's): row k
  // of L holds every node reached in the tree from the nonzeros above the diagonal in column k.
  std::vector<Index> parent(n), tag(n);
  std::vector<std::int64_t> count(n, 0);
  for (Index k = 0; k < n; ++k) {
    parent[k] = kNone;
    tag[k] = k;
    for (SparseMatrix::InnerIterator it(ap, k); it; ++it)
      for (Index i = static_cast<Index>(it.index()); i < k && tag[i] != k; i = parent[i]) {
        if (parent[i] == kNone) parent[i] = k;
        ++count[i];
        tag[i] = k;
      }
  }
  for (const std::int64_t c : count) {
    s.factor_nonzeros += static_cast<double>(c);
    s.factor_flops += static_cast<double>(c) * static_cast<double>(c);
  }
  s.analysed = true;
  return s;
}

bool PressureSolver::fallback_used() const { return impl_->fallback_used_; }

std::string PressureSolver::description() const { return method_name(impl_->method_); }

}  // namespace sbrm
