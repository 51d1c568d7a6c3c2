#include "solver/impes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "solver/pressure_solver.hpp"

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
  const bool large = ps.unknowns() > kTryDirectMaxUnknowns;
  ps.set_method(pb.linear_solver != LinearSolver::Auto ? pb.linear_solver
                : large && amg_built()                 ? LinearSolver::Amg
                                                       : LinearSolver::Cg);
  bool choose = pb.linear_solver == LinearSolver::Auto && !large;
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
          std::vector<LinearSolver> candidates{LinearSolver::Cg, LinearSolver::Ldlt};
          if (amg_built()) candidates.push_back(LinearSolver::Amg);
          double best = INFINITY;
          std::vector<double> p_best;
          LinearSolver chosen = LinearSolver::Cg;
          std::string failures;
          for (const LinearSolver candidate : candidates) {
            std::vector<double> p_try = p;
            ps.set_method(candidate);
            const auto tc = Clock::now();
            try {
              const PressureSolve s_try = ps.solve(c, pb.inflow, p_try);
              const double t_try = since(tc);
              if (t_try < best) {
                best = t_try;
                p_best = std::move(p_try);
                chosen = candidate;
                res = s_try.residual;
                it = s_try.iterations;
              }
            } catch (const NotConverged& e) {
              failures += fmt::format("; {}: {}", ps.description(), e.what());
            }
          }
          if (p_best.empty())
            throw NotConverged("no linear solver solved the first pressure system" + failures);
          p = std::move(p_best);
          ps.set_method(chosen);
          choose = false;
        } else {
          const PressureSolve s = ps.solve(c, pb.inflow, p);
          res = s.residual;
          it = s.iterations;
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
  r.solver = ps.description();
  if (pb.linear_solver == LinearSolver::Auto)
    r.solver += large ? " (large system)" : " (fastest on the first solve)";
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
