#include "solver/impes.hpp"

#include <fmt/format.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <memory>

#include "core/error.hpp"
#ifdef SBRM_WITH_HYPRE
#include "solver/amg.hpp"
#endif

namespace sbrm {
namespace {

// "auto": up to this many unknowns the first pressure solve is done by every solver and the fastest
// is kept (measured: LDLT 81 ms vs CG+IC 420 ms on the 30k-node Buckley-Leverett slab, but
// 0.53 s vs 0.14 s on the 18k-node paper mesh; at 206k unknowns LDLT takes 767 s, CG+IC 6 s, so
// large systems go to BoomerAMG-CG where hypre is built in, else to CG+IC).
constexpr Index kTryDirectMaxUnknowns = 60000;

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Mobility {
  const FlowProblem& p;
  double water(double s) const { return p.relperm.krw(s) / p.mu_w; }
  double oil(double s) const { return p.relperm.kro(s) / p.mu_o; }
  double total(double s) const { return water(s) + oil(s); }
  double fw(double s) const {
    const double w = water(s), t = w + oil(s);
    return t > 0 ? w / t : 1.0;
  }
};

enum class Method { Cg, Ldlt, Amg };

const char* method_name(Method m) {
  switch (m) {
    case Method::Ldlt:
      return "Eigen SimplicialLDLT (symbolic analysis reused)";
    case Method::Amg:
      return "hypre BoomerAMG-preconditioned CG";
    case Method::Cg:
      break;
  }
  return "Eigen ConjugateGradient + IncompleteCholesky";
}

// The pressure system on the free nodes, with its sparsity pattern built once.
class PressureSolver {
 public:
  PressureSolver(const DualMesh& d, const std::vector<double>& dirichlet) : d_(d), dir_(dirichlet) {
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

  // Solves sum_j c_ij (p_i - p_j) = q_i on the free nodes; returns the true relative residual.
  double solve(const std::vector<double>& c, const std::vector<double>& q, std::vector<double>& p,
               size_t& iterations) {
    for (Index i = 0; i < n_; ++i) *diag_[i] = 0;
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n_);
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
    if (method_ == Method::Ldlt) {
      // Direct LDL^T with the symbolic analysis done once (the pattern never changes).
      if (!ldlt_analyzed_) {
        ldlt_.analyzePattern(A_);
        ldlt_analyzed_ = true;
      }
      ldlt_.factorize(A_);
      if (ldlt_.info() != Eigen::Success)
        throw NotConverged("the LDL^T factorisation of the pressure matrix failed");
      const Eigen::VectorXd x = ldlt_.solve(rhs);
      iterations = 0;
      return finish(x, rhs, p);
    }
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
#ifdef SBRM_WITH_HYPRE
    if (method_ == Method::Amg) {
      if (!amg_) amg_ = std::make_unique<AmgCg>();
      amg_->set_matrix(static_cast<int>(n_), A_.outerIndexPtr(), A_.innerIndexPtr(),
                       A_.valuePtr());  // symmetric: CSC = CSR
      if (rebuild) amg_->refresh();
      precond_ready_ = true;
      ++solves_since_factor_;
      iterations = amg_->solve(rhs.data(), x.data(), tol_);
      last_iterations_ = iterations;
      if (factor_iterations_ == 0) factor_iterations_ = iterations;
      return finish(x, rhs, p);
    }
#endif
    if (rebuild) {
      cg_.setTolerance(tol_);
      cg_.setMaxIterations(20000);
      cg_.compute(A_);
      precond_ready_ = true;
    }
    ++solves_since_factor_;
    auto& cg = cg_;
    const Eigen::VectorXd x0 = x;
    x = cg.solveWithGuess(rhs, x0);
    iterations = static_cast<size_t>(cg.iterations());
    last_iterations_ = iterations;
    if (factor_iterations_ == 0) factor_iterations_ = iterations;
    if (cg.info() != Eigen::Success) {
      // Not an M-matrix (wrong-sign edges) can defeat CG: fall back to a direct factorisation.
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A_);
      if (ldlt.info() != Eigen::Success)
        throw NotConverged("the pressure system could not be solved (CG and LDLT failed)");
      x = ldlt.solve(rhs);
      fallback_used_ = true;
    }
    return finish(x, rhs, p);
  }
  void set_tolerance(double t) { tol_ = t; }
  void set_method(Method m) {
    if (m != method_) precond_ready_ = false;
    method_ = m;
  }
  Method method() const { return method_; }
  Index unknowns() const { return n_; }
  bool fallback_used() const { return fallback_used_; }

 private:
  // Writes the solution into p (the fixed values at the Dirichlet nodes); the true relative residual.
  double finish(const Eigen::VectorXd& x, const Eigen::VectorXd& rhs, std::vector<double>& p) const {
    for (size_t i = 0; i < unknown_.size(); ++i) p[i] = unknown_[i] != kNone ? x[unknown_[i]] : dir_[i];
    const double bn = rhs.norm(), rn = (A_ * x - rhs).norm();
    return bn > 0 ? rn / bn : rn;
  }

  const DualMesh& d_;
  const std::vector<double>& dir_;
  std::vector<Index> unknown_;
  Index n_ = 0;
  Eigen::SparseMatrix<double> A_;
  std::vector<double*> diag_;
  std::vector<std::array<double*, 2>> off_;
  double tol_ = 1e-10;
  bool fallback_used_ = false;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                           Eigen::IncompleteCholesky<double>>
      cg_;
  bool precond_ready_ = false;
  Method method_ = Method::Cg;
  bool ldlt_analyzed_ = false;
#ifdef SBRM_WITH_HYPRE
  std::unique_ptr<AmgCg> amg_;
#endif
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt_;
  size_t solves_since_factor_ = 0, last_iterations_ = 0, factor_iterations_ = 0;
};

}  // namespace

FlowResult run_impes(const TetMesh& m, const DualMesh& d, const FlowProblem& pb,
                     const std::function<void(const FlowSnapshot&)>& snapshot) {
  const size_t np = m.points.size(), ne = d.edges.size();
  SBRM_REQUIRE(pb.dirichlet.size() == np && pb.inflow.size() == np, "boundary data must be given per node");
  SBRM_REQUIRE(pb.porosity.size() == m.tets.size(), "one porosity per tet is needed");
  SBRM_REQUIRE(pb.end_time > 0, "the simulated time must be positive (simulation.end_time)");
  const Mobility mob{pb};
  FlowResult r;
  const auto trans = edge_transmissibility(m, d, pb.k);
  r.wrong_sign = count_wrong_sign_edges(m, d, trans);
  // Pore volume per control volume.
  std::vector<double> pore(np, 0.0);
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const auto& v = m.tets[t];
    const double vol = tet_volume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
    for (Index k : v) pore[k] += 0.25 * vol * pb.porosity[t];
  }
  std::vector<double>& sw = r.sw;
  sw.assign(np, pb.initial_sw);
  std::vector<double>& p = r.pressure;
  p.assign(np, 0.0);
  for (size_t i = 0; i < np; ++i)
    if (!std::isnan(pb.dirichlet[i])) p[i] = pb.dirichlet[i];
  PressureSolver ps(d, pb.dirichlet);
  ps.set_tolerance(pb.solver_tolerance);
#ifdef SBRM_WITH_HYPRE
  constexpr bool amg_built = true;
#else
  constexpr bool amg_built = false;
#endif
  if (pb.linear_solver == "amg" && !amg_built)
    throw Error(
        "simulation.linear_solver: 'amg' needs hypre, and this sbrm was built without it "
        "(install libhypre-dev and rebuild; or choose auto, cg or ldlt)");
  const bool large = ps.unknowns() > kTryDirectMaxUnknowns;
  ps.set_method(pb.linear_solver == "ldlt"  ? Method::Ldlt
                : pb.linear_solver == "amg" ? Method::Amg
                : pb.linear_solver == "cg"  ? Method::Cg
                : large && amg_built        ? Method::Amg
                                            : Method::Cg);
  bool choose = pb.linear_solver == "auto" && !large;
  double in_place0 = 0;
  for (size_t i = 0; i < np; ++i) in_place0 += pore[i] * sw[i];
  std::vector<double> c(ne), flux(ne), out(np), ext(np), dS(np), fw(np), lam(np), leave(np), lo(np), hi(np);
  // Secant slopes of f_w on a grid of [S_iw, 1]: the local Lipschitz bound of the explicit step.
  constexpr int kBins = 1000;
  const double s_lo = pb.relperm.swi, s_w = (1 - pb.relperm.swi) / kBins;
  std::vector<double> slope(kBins);
  for (int k = 0; k < kBins; ++k)
    slope[k] = 1.02 * std::abs(mob.fw(s_lo + s_w * (k + 1)) - mob.fw(s_lo + s_w * k)) / s_w;
  // Range maxima of the slopes in O(1) (sparse table): table[l][k] = max of slope[k .. k + 2^l).
  std::vector<std::vector<double>> table{slope};
  for (int l = 1; (1 << l) <= kBins; ++l) {
    const auto& prev = table.back();
    std::vector<double> next(kBins - (1 << l) + 1);
    for (size_t k = 0; k < next.size(); ++k) next[k] = std::max(prev[k], prev[k + (1 << (l - 1))]);
    table.push_back(std::move(next));
  }
  auto lipschitz = [&](double a, double b) {
    // One bin more on each side: a secant inside a bin can exceed that bin's own secant slope.
    const int ka = std::clamp(static_cast<int>((a - s_lo) / s_w) - 1, 0, kBins - 1);
    const int kb = std::clamp(static_cast<int>((b - s_lo) / s_w) + 1, 0, kBins - 1);
    const int l = std::bit_width(static_cast<unsigned>(kb - ka + 1)) - 1;
    return std::max(table[l][ka], table[l][kb - (1 << l) + 1]);
  };
  if (snapshot) snapshot({0.0, &p, &sw});
  int next_output = 1;
  double t = 0;
  bool first = true;
  while (t < pb.end_time * (1 - 1e-14)) {
    for (size_t i = 0; i < np; ++i) {
      fw[i] = mob.fw(sw[i]);
      lam[i] = mob.total(sw[i]);
    }
    // Pressure with the total mobility upwinded per edge (by the last potential difference),
    // then the total fluxes i -> j. With a fixed pressure the fluxes of the first solve are kept.
    if (first || !pb.fixed_pressure) {
      const auto t0 = Clock::now();
      for (int pass = 0; pass < (first ? 2 : 1); ++pass) {
        // The first step has no flow direction yet: solve with mean mobilities, then upwind.
        for (size_t e = 0; e < ne; ++e) {
          const Index i = d.edges[e][0], j = d.edges[e][1];
          c[e] = (first && pass == 0 ? 0.5 * (lam[i] + lam[j]) : lam[p[i] >= p[j] ? i : j]) * trans[e];
        }
        size_t it = 0;
        double res = 0;
        if (choose) {
          // Measure every solver on this first solve and keep the fastest that succeeded.
          std::vector<Method> candidates{Method::Cg, Method::Ldlt};
          if (amg_built) candidates.push_back(Method::Amg);
          double best = INFINITY;
          std::vector<double> p_best;
          Method chosen = Method::Cg;
          std::string failures;
          for (const Method candidate : candidates) {
            std::vector<double> p_try = p;
            size_t it_try = 0;
            ps.set_method(candidate);
            const auto tc = Clock::now();
            try {
              const double res_try = ps.solve(c, pb.inflow, p_try, it_try);
              const double t_try = since(tc);
              if (t_try < best) {
                best = t_try;
                p_best = std::move(p_try);
                chosen = candidate;
                res = res_try;
                it = it_try;
              }
            } catch (const NotConverged& e) {
              failures += fmt::format("; {}: {}", method_name(candidate), e.what());
            }
          }
          if (p_best.empty())
            throw NotConverged("no linear solver solved the first pressure system" + failures);
          p = std::move(p_best);
          ps.set_method(chosen);
          choose = false;
        } else {
          res = ps.solve(c, pb.inflow, p, it);
        }
        r.max_pressure_residual = std::max(r.max_pressure_residual, res);
        r.max_solver_iterations = std::max(r.max_solver_iterations, it);
        ++r.pressure_solves;
      }
      r.pressure_s += since(t0);
      std::fill(out.begin(), out.end(), 0.0);
      // The fluxes of the system just solved (its upwinding), so that every free control volume
      // is exactly balanced; the saturation is then upwinded by the sign of these fluxes.
      for (size_t e = 0; e < ne; ++e) {
        const Index i = d.edges[e][0], j = d.edges[e][1];
        flux[e] = c[e] * (p[i] - p[j]);
        out[i] += flux[e];
        out[j] -= flux[e];
      }
      for (size_t i = 0; i < np; ++i) ext[i] = std::isnan(pb.dirichlet[i]) ? 0.0 : out[i] - pb.inflow[i];
      first = false;
    }
    const auto t1 = Clock::now();
    // Stable step: dt <= cfl * pore / (outflow * L), with outflow every flux leaving the control
    // volume (to neighbours and, produced, to the outside) and L the largest slope of f_w between
    // the saturations the update mixes (its own, its upstream neighbours', 1 where water enters).
    std::fill(leave.begin(), leave.end(), 0.0);
    for (size_t i = 0; i < np; ++i) {
      lo[i] = hi[i] = sw[i];
      if (pb.inflow[i] > 0 || ext[i] > 0) hi[i] = 1.0;
    }
    for (size_t e = 0; e < ne; ++e) {
      const Index i = d.edges[e][0], j = d.edges[e][1];
      const Index up = flux[e] >= 0 ? i : j, down = flux[e] >= 0 ? j : i;
      leave[up] += std::abs(flux[e]);
      lo[down] = std::min(lo[down], sw[up]);
      hi[down] = std::max(hi[down], sw[up]);
    }
    double dt = pb.end_time - t;
    for (size_t i = 0; i < np; ++i) {
      const double o = std::max(leave[i] + std::max(0.0, -ext[i]), pb.inflow[i] + std::max(0.0, ext[i]));
      const double L = lipschitz(lo[i], hi[i]);
      if (o > 0 && L > 0) dt = std::min(dt, pb.cfl * pore[i] / (o * L));
    }
    const double t_out = pb.end_time * next_output / pb.outputs;
    if (t + dt > t_out) dt = t_out - t;
    // Explicit single-point upstream update of the water saturation.
    std::fill(dS.begin(), dS.end(), 0.0);
    double inj = 0, prod = 0;
    for (size_t e = 0; e < ne; ++e) {
      const Index i = d.edges[e][0], j = d.edges[e][1];
      const double w = flux[e] * fw[flux[e] >= 0 ? i : j];
      dS[i] -= w;
      dS[j] += w;
    }
    for (size_t i = 0; i < np; ++i) {
      double q = pb.inflow[i];      // water through the inflow boundary
      if (ext[i] > 0) q += ext[i];  // injected at a fixed-pressure node (water)
      inj += q;
      if (ext[i] < 0) {
        const double pw = -ext[i] * fw[i];  // produced by fractional flow
        q -= pw;
        prod += pw;
      }
      dS[i] += q;
    }
    double in_place = 0;
    for (size_t i = 0; i < np; ++i) {
      if (pore[i] > 0) sw[i] += dt * dS[i] / pore[i];
      r.sw_min = std::min(r.sw_min, sw[i]);
      r.sw_max = std::max(r.sw_max, sw[i]);
      in_place += pore[i] * sw[i];
    }
    t += dt;
    r.injected += dt * inj;
    r.produced += dt * prod;
    r.in_place_change = in_place - in_place0;
    if (r.injected > 0)
      r.mass_balance_rel =
          std::max(r.mass_balance_rel, std::abs(r.injected - r.produced - r.in_place_change) / r.injected);
    ++r.steps;
    r.transport_s += since(t1);
    if (t >= t_out * (1 - 1e-14)) {
      if (snapshot) snapshot({t, &p, &sw});
      ++next_output;
    }
    if (r.steps > 10000000)
      throw NotConverged("more than 10 million time steps; the explicit step has collapsed");
  }
  r.time = t;
  r.solver = method_name(ps.method());
  if (pb.linear_solver == "auto") r.solver += large ? " (large system)" : " (fastest on the first solve)";
  if (ps.fallback_used()) r.solver += " (with SimplicialLDLT where CG failed)";
  return r;
}

std::vector<Vec3> tet_velocities(const TetMesh& m, const FlowProblem& pb, const std::vector<double>& p,
                                 const std::vector<double>& sw) {
  const Mobility mob{pb};
  std::vector<Vec3> u(m.tets.size());
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const auto& v = m.tets[t];
    const auto g = p1_gradients(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
    Vec3 grad;
    double s = 0;
    for (int k = 0; k < 4; ++k) {
      grad += p[v[k]] * g[k];
      s += 0.25 * sw[v[k]];
    }
    const double lam = mob.total(s);
    u[t] = {-lam * pb.k.kh[t] * grad.x, -lam * pb.k.kh[t] * grad.y, -lam * pb.k.kv[t] * grad.z};
  }
  return u;
}

}  // namespace sbrm
