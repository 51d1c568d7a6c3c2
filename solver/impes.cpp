#include "solver/impes.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.hpp"
#include "solver/fractional_flow.hpp"
#include "solver/pressure_solver.hpp"
#include "solver/transport.hpp"

namespace sbrm {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The fields of a run beside the pressure and saturation: per node and per edge, with the work
// arrays of the steps (allocated once).
struct Fields {
  std::vector<double> trans;    // per edge: T_ij
  std::vector<double> pore;     // per node: pore volume of the control volume [m^3]
  std::vector<double> c, flux;  // per edge: coefficient of the last pressure system, total flux i -> j
  std::vector<double> ext;      // per node: total flow out of the model at fixed-pressure nodes
  std::vector<double> fw, lam;  // per node: f_w and the total mobility at the current S_w
  std::vector<double> out;      // per node: work array

  Fields(const TetMesh& m, const DualMesh& d, const FlowProblem& pb)
      : trans(edge_transmissibility(m, d, pb.k)) {
    const size_t np = m.points.size(), ne = d.edges.size();
    pore.assign(np, 0.0);
    for (size_t t = 0; t < m.tets.size(); ++t) {
      const auto& v = m.tets[t];
      const double vol = tet_volume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
      for (Index k : v) pore[k] += 0.25 * vol * pb.porosity[t];
    }
    for (auto* v : {&c, &flux}) v->assign(ne, 0.0);
    for (auto* v : {&ext, &fw, &lam, &out}) v->assign(np, 0.0);
  }
};

// The pressure with the total mobility upwinded per edge (by the last potential difference), then
// the total fluxes i -> j. The first step has no flow direction yet: it solves with the mean
// mobilities first, then upwinds.
void pressure_step(const DualMesh& d, const FlowProblem& pb, bool first, PressureSolver& ps, Fields& f,
                   std::vector<double>& p, FlowResult& r) {
  const auto t0 = Clock::now();
  for (int pass = 0; pass < (first ? 2 : 1); ++pass) {
    for (size_t e = 0; e < d.edges.size(); ++e) {
      const Index i = d.edges[e][0], j = d.edges[e][1];
      f.c[e] = (first && pass == 0 ? 0.5 * (f.lam[i] + f.lam[j]) : f.lam[p[i] >= p[j] ? i : j]) * f.trans[e];
    }
    const PressureSolve s = ps.solve(f.c, pb.inflow, p);
    r.max_pressure_residual = std::max(r.max_pressure_residual, s.residual);
    r.max_solver_iterations = std::max(r.max_solver_iterations, s.iterations);
    ++r.pressure_solves;
  }
  r.pressure_s += since(t0);
  // The fluxes of the system just solved (its upwinding), so that every free control volume
  // is exactly balanced; the saturation is then upwinded by the sign of these fluxes.
  std::fill(f.out.begin(), f.out.end(), 0.0);
  for (size_t e = 0; e < d.edges.size(); ++e) {
    const Index i = d.edges[e][0], j = d.edges[e][1];
    f.flux[e] = f.c[e] * (p[i] - p[j]);
    f.out[i] += f.flux[e];
    f.out[j] -= f.flux[e];
  }
  for (size_t i = 0; i < p.size(); ++i)
    f.ext[i] = std::isnan(pb.dirichlet[i]) ? 0.0 : f.out[i] - pb.inflow[i];
}

}  // namespace

FlowResult run_impes(const TetMesh& m, const DualMesh& d, const FlowProblem& pb,
                     const std::function<void(const FlowSnapshot&)>& snapshot) {
  const size_t np = m.points.size();
  SBRM_REQUIRE(pb.dirichlet.size() == np && pb.inflow.size() == np, "boundary data must be given per node");
  SBRM_REQUIRE(pb.porosity.size() == m.tets.size(), "one porosity per tet is needed");
  SBRM_REQUIRE(pb.end_time > 0, "the simulated time must be positive (simulation.end_time)");
  const Mobility mob{pb.relperm, pb.mu_w, pb.mu_o};
  FlowResult r;
  Fields f(m, d, pb);
  r.wrong_sign = count_wrong_sign_edges(m, d, f.trans);
  std::vector<double>& sw = r.sw;
  sw.assign(np, pb.initial_sw);
  std::vector<double>& p = r.pressure;
  p.assign(np, 0.0);
  for (size_t i = 0; i < np; ++i)
    if (!std::isnan(pb.dirichlet[i])) p[i] = pb.dirichlet[i];
  PressureSolver ps(d, pb.dirichlet);
  ps.set_tolerance(pb.solver_tolerance);
  const auto t_choice = Clock::now();
  const LinearSolverChoice choice =
      pb.linear_solver == LinearSolver::Auto
          ? choose_linear_solver(ps.analyse_structure(), amg_built())
          : LinearSolverChoice{pb.linear_solver, "chosen in the model (simulation.linear_solver)"};
  ps.set_method(choice.solver);
  r.linear_solver = choice.solver;
  r.linear_solver_reason = choice.reason;
  r.pressure_s += since(t_choice);  // the structure analysis of auto
  double in_place0 = 0;
  for (size_t i = 0; i < np; ++i) in_place0 += f.pore[i] * sw[i];
  TransportOptions to = pb.transport;
  to.cfl = pb.cfl;
  SaturationTransport transport(m, d, f.pore, pb.inflow, FractionalFlow::of(mob), to);
  r.transport = to.scheme;
  r.time_stepping = to.stepping;
  if (snapshot) snapshot({0.0, &p, &sw});
  int next_output = 1;
  double t = 0;
  bool first = true;
  while (t < pb.end_time * (1 - 1e-14)) {
    for (size_t i = 0; i < np; ++i) {
      f.fw[i] = mob.fw(sw[i]);
      f.lam[i] = mob.total(sw[i]);
    }
    // With a fixed pressure the fluxes of the first solve are kept.
    if (first || !pb.fixed_pressure) {
      pressure_step(d, pb, first, ps, f, p, r);
      transport.set_flow(f.flux, f.ext);
      r.implicit_nodes = std::max(r.implicit_nodes, transport.implicit_nodes());
      r.cyclic_blocks = std::max(r.cyclic_blocks, transport.cyclic_blocks());
      if (first) r.median_throughput_s = transport.median_throughput_time();
      first = false;
    }
    const auto t1 = Clock::now();
    const double t_out = pb.end_time * next_output / pb.outputs;
    double cap = pb.end_time - t;
    if (t + cap > t_out) cap = t_out - t;
    const TransportStep st = transport.advance(sw, cap);
    t += st.dt;
    ++r.steps;
    r.implicit_sweeps += st.implicit_sweeps;
    r.injected += st.injected;
    r.produced += st.produced;
    double in_place = 0;
    for (size_t i = 0; i < np; ++i) {
      r.sw_min = std::min(r.sw_min, sw[i]);
      r.sw_max = std::max(r.sw_max, sw[i]);
      in_place += f.pore[i] * sw[i];
    }
    r.in_place_change = in_place - in_place0;
    if (r.injected > 0)
      r.mass_balance_rel =
          std::max(r.mass_balance_rel, std::abs(r.injected - r.produced - r.in_place_change) / r.injected);
#ifndef NDEBUG
    // Debug builds assert the balance and the bounds at every step.
    SBRM_REQUIRE(r.mass_balance_rel <= 1e-11, "the water balance is off by more than 1e-11");
    SBRM_REQUIRE(r.sw_min >= pb.relperm.swi - 1e-9 && r.sw_max <= 1 + 1e-9, "S_w left [S_iw, 1]");
#endif
    r.transport_s += since(t1);
    if (t >= t_out * (1 - 1e-14)) {
      if (snapshot) snapshot({t, &p, &sw});
      ++next_output;
    }
    if (pb.progress) pb.progress({t, pb.end_time, r.steps});
    if (r.steps > 10000000)
      throw NotConverged("more than 10 million time steps; the explicit step has collapsed");
  }
  r.time = t;
  r.solver = ps.description();
  if (pb.linear_solver == LinearSolver::Auto) r.solver += " (auto)";
  if (ps.fallback_used()) r.solver += " (with SimplicialLDLT where CG failed)";
  return r;
}

std::vector<Vec3> tet_velocities(const TetMesh& m, const FlowProblem& pb, const std::vector<double>& p,
                                 const std::vector<double>& sw) {
  const Mobility mob{pb.relperm, pb.mu_w, pb.mu_o};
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
