#include "solver/impes.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "core/error.hpp"
#include "solver/fractional_flow.hpp"
#include "solver/pressure_solver.hpp"
#include "solver/transport.hpp"

namespace sbrm {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

// The pressure system: the dual mesh's nodes and edges, and where Peaceman wells exist one more
// node per such well (its bottom-hole pressure) joined to each of its nodes by an edge of
// coefficient WI lambda_t. A well under pressure control is a fixed node of the system, under rate
// control a free node with its rate as the source. Each edge carries a flux c (p_a - p_b) + beta
// (beta: the gravity and capillary terms of the phase potentials, the wellbore's hydrostatic head).
class FlowSystem {
 public:
  FlowSystem(const TetMesh& m, const DualMesh& d, const FlowProblem& pb, const Mobility& mob,
             const PhaseProperties& ph, Fields& f, FlowResult& r)
      : m_(m), d_(d), pb_(pb), mob_(mob), ph_(ph), f_(f), r_(r), np_(m.points.size()), ne_(d.edges.size()) {
    wells_ = pb.wells;
    perforated_.assign(np_, 0);
    std::vector<Index> peaceman;
    for (size_t w = 0; w < wells_.size(); ++w) {
      FlowWell& fw = wells_[w];
      for (Index n : fw.nodes) perforated_[n] = 1;
      if (fw.model != WellModel::Peaceman) continue;
      peaceman_index(m, d, pb.k, f.trans, fw);
      peaceman.push_back(static_cast<Index>(w));
    }
    phases_ = ph.gravity || ph.capillary();
    // The system's nodes: the mesh's, then the Peaceman wells'.
    virtual_.assign(wells_.size(), kNone);
    sys_dir_ = pb.dirichlet;
    sys_q_ = pb.inflow;
    for (Index w : peaceman) {
      virtual_[w] = static_cast<Index>(sys_dir_.size());
      sys_dir_.push_back(kNaN);
      sys_q_.push_back(0.0);
    }
    if (!peaceman.empty()) {
      aug_.edges = d.edges;
      for (Index w : peaceman)
        for (size_t s = 0; s < wells_[w].nodes.size(); ++s) {
          aug_.edges.push_back({wells_[w].nodes[s], virtual_[w]});
          conn_.push_back({w, static_cast<Index>(s)});
        }
    }
    sys_c_.assign(system().edges.size(), 0.0);
    sys_beta_.assign(system().edges.size(), 0.0);
    q_eff_.assign(sys_dir_.size(), 0.0);
    p_.assign(sys_dir_.size(), 0.0);
    control_.assign(wells_.size(), WellControl::Pressure);
    flowing_fw_.assign(wells_.size(), 0.0);
    bhp_.assign(wells_.size(), kNaN);
    for (size_t w = 0; w < wells_.size(); ++w) {
      const FlowWell& fw = wells_[w];
      if (fw.model == WellModel::Dirichlet) {
        bhp_[w] = fw.pressure;
        continue;
      }
      SBRM_REQUIRE(std::isfinite(fw.rate) || std::isfinite(fw.pressure),
                   "well '" << fw.name << "' needs a rate or a pressure");
      control_[w] = std::isfinite(fw.rate) ? WellControl::Rate : WellControl::Pressure;
    }
    z_ref_.assign(wells_.size(), 0.0);
    for (size_t w = 0; w < wells_.size(); ++w) {
      double z = -std::numeric_limits<double>::infinity();
      for (Index n : wells_[w].nodes) z = std::max(z, m.points[n].z);
      z_ref_[w] = z;
    }
    // Incompressible flow needs one fixed pressure: where neither a node nor a well's pressure
    // fixes one, the first well with a pressure constraint starts at it (producers first); a
    // model without wells, inflow or outlet (closed) is fixed at its highest node.
    if (!any_fixed()) {
      Index pick = kNone;
      for (int prod = 1; prod >= 0 && pick == kNone; --prod)
        for (Index w : peaceman)
          if (pick == kNone && wells_[w].injector != (prod == 1) && std::isfinite(wells_[w].pressure))
            pick = w;
      if (pick != kNone) {
        control_[pick] = WellControl::Pressure;
      } else if (peaceman.empty() &&
                 std::none_of(pb.inflow.begin(), pb.inflow.end(), [](double q) { return q != 0; })) {
        Index top = 0;
        for (size_t i = 1; i < np_; ++i)
          if (m.points[i].z > m.points[top].z) top = static_cast<Index>(i);
        reference_node_ = top;
      } else {
        throw InvalidInput(
            "the flow is incompressible and nothing fixes the pressure: the wells' rates would have to "
            "balance exactly; expected a well with a pressure (a bottom-hole pressure or a limit), a "
            "Dirichlet well or an outlet");
      }
    }
    apply_controls();
    for (size_t i = 0; i < sys_dir_.size(); ++i)
      if (!std::isnan(sys_dir_[i])) p_[i] = sys_dir_[i];
  }

  const DualMesh& system() const { return aug_.edges.empty() ? d_ : aug_; }
  const std::vector<double>& dirichlet() const { return sys_dir_; }
  const std::vector<FlowWell>& wells() const { return wells_; }
  WellControl control(size_t w) const { return control_[w]; }
  double bhp(size_t w) const { return bhp_[w]; }
  bool phases() const { return phases_; }

  // One pressure solve with the controls in force, then the checks of the constraints: true when
  // a well switched (the solver must be rebuilt and the step solved again).
  void solve(PressureSolver& ps, bool first, const std::vector<double>& sw) {
    const auto t0 = Clock::now();
    for (int pass = 0; pass < (first ? 2 : 1); ++pass) {
      coefficients(first && pass == 0, sw);
      const PressureSolve s = ps.solve(sys_c_, q_eff_, p_);
      r_.max_pressure_residual = std::max(r_.max_pressure_residual, s.residual);
      r_.max_solver_iterations = std::max(r_.max_solver_iterations, s.iterations);
      ++r_.pressure_solves;
    }
    r_.pressure_s += since(t0);
    // The fluxes of the system just solved, so that every free control volume is exactly
    // balanced; the saturation is then transported with these fluxes.
    std::fill(f_.out.begin(), f_.out.end(), 0.0);
    for (size_t e = 0; e < ne_; ++e) {
      const Index i = d_.edges[e][0], j = d_.edges[e][1];
      f_.flux[e] = sys_c_[e] * (p_[i] - p_[j]) + sys_beta_[e];
      f_.out[i] += f_.flux[e];
      f_.out[j] -= f_.flux[e];
    }
    for (size_t i = 0; i < np_; ++i)
      f_.ext[i] = std::isnan(sys_dir_[i]) && !perforated_[i] ? 0.0 : f_.out[i] - pb_.inflow[i];
    // A closed model's reference node is balanced (its imbalance is rounding): nothing enters there.
    if (reference_node_ != kNone) f_.ext[reference_node_] = 0;
    for (size_t w = 0; w < wells_.size(); ++w)
      if (virtual_[w] != kNone) bhp_[w] = p_[virtual_[w]];
    std::copy(p_.begin(), p_.begin() + static_cast<long>(np_), r_.pressure.begin());
  }

  // The wells' constraints after a solve: a well over its other constraint switches to it (logged).
  bool switch_controls(double t) {
    bool changed = false;
    for (size_t w = 0; w < wells_.size(); ++w) {
      const FlowWell& fw = wells_[w];
      if (fw.model != WellModel::Peaceman) continue;
      const double sign = fw.injector ? 1.0 : -1.0;
      if (control_[w] == WellControl::Rate) {
        if (!std::isfinite(fw.pressure) || !(sign * (bhp_[w] - fw.pressure) > 1e-9 * std::abs(fw.pressure)))
          continue;
        log(t, w, WellControl::Pressure,
            fmt::format("the BHP {:.6g} bar at its rate {} the {} of {:.6g} bar", bhp_[w] / 1e5,
                        fw.injector ? "exceeds" : "falls below", fw.injector ? "maximum" : "minimum",
                        fw.pressure / 1e5));
      } else {
        if (!std::isfinite(fw.rate)) continue;
        double q = 0;
        for (Index n : fw.nodes) q += sign * f_.ext[n];
        const double target = reservoir_rate(w);
        if (!(q > target * (1 + 1e-9))) continue;
        control_[w] = WellControl::Rate;  // the last fixed pressure of an incompressible model stays
        const bool fixed = any_fixed();
        control_[w] = WellControl::Pressure;
        if (!fixed) continue;
        log(t, w, WellControl::Rate,
            fmt::format("the rate {:.6g} m3/day at its BHP exceeds the rate of {:.6g} m3/day", q * 86400,
                        target * 86400));
      }
      changed = true;
    }
    if (changed) apply_controls();
    return changed;
  }

  // After a transport step: the wells' flowing water fraction (the wellbore's density, the
  // surface rate of a producer).
  void update_flowing(const std::vector<double>& sw) {
    for (size_t w = 0; w < wells_.size(); ++w) {
      double lw = 0, lt = 0;
      const FlowWell& fw = wells_[w];
      for (size_t s = 0; s < fw.nodes.size(); ++s) {
        const double wi = fw.index.empty() ? 1.0 : fw.index[s];
        lw += wi * mob_.water(sw[fw.nodes[s]]);
        lt += wi * mob_.total(sw[fw.nodes[s]]);
      }
      flowing_fw_[w] = fw.injector ? 1.0 : (lt > 0 ? lw / lt : 0.0);
    }
  }

 private:
  bool any_fixed() const {
    if (reference_node_ != kNone) return true;
    for (size_t i = 0; i < np_; ++i)
      if (!std::isnan(pb_.dirichlet[i])) return true;
    for (size_t w = 0; w < wells_.size(); ++w)
      if (virtual_[w] != kNone && control_[w] == WellControl::Pressure) return true;
    return false;
  }
  // The reservoir rate a rate-controlled well aims at [m^3/s].
  double reservoir_rate(size_t w) const {
    const FlowWell& fw = wells_[w];
    if (!fw.surface_rate) return fw.rate;
    if (fw.injector) return fw.rate * pb_.b_w;
    const double f = flowing_fw_[w];
    return fw.rate / (f / pb_.b_w + (1 - f) / pb_.b_o);
  }
  void apply_controls() {
    for (size_t w = 0; w < wells_.size(); ++w) {
      const Index v = virtual_[w];
      if (v == kNone) continue;
      sys_dir_[v] = control_[w] == WellControl::Pressure ? wells_[w].pressure : kNaN;
    }
    if (reference_node_ != kNone) sys_dir_[reference_node_] = pb_.reference_pressure;
  }
  void log(double t, size_t w, WellControl to, std::string why) {
    r_.well_events.push_back({t, wells_[w].name, control_[w], to, std::move(why)});
    control_[w] = to;
  }

  // The coefficients c and beta of every edge of the system, and the sources.
  void coefficients(bool mean, const std::vector<double>& sw) {
    const auto& T = f_.trans;
    if (!phases_) {
      // The total mobility upwinded by the last potential difference (the first step has no flow
      // direction yet: the mean mobilities first).
      for (size_t e = 0; e < ne_; ++e) {
        const Index i = d_.edges[e][0], j = d_.edges[e][1];
        sys_c_[e] = (mean ? 0.5 * (f_.lam[i] + f_.lam[j]) : f_.lam[p_[i] >= p_[j] ? i : j]) * T[e];
        sys_beta_[e] = 0;
      }
    } else {
      // Each phase's mobility upwinded by its own potential difference at the last pressure.
      for (size_t e = 0; e < ne_; ++e) {
        const Index i = d_.edges[e][0], j = d_.edges[e][1];
        const double dz = m_.points[i].z - m_.points[j].z;
        const double dpc = ph_.pc(sw[i]) - ph_.pc(sw[j]);
        const double dp = p_[i] - p_[j];
        const double gw = -dpc + ph_.gw() * dz, go = ph_.go() * dz;
        double lw, lo;
        if (mean) {
          lw = 0.5 * (mob_.water(sw[i]) + mob_.water(sw[j]));
          lo = 0.5 * (mob_.oil(sw[i]) + mob_.oil(sw[j]));
        } else {
          lw = mob_.water(sw[dp + gw >= 0 ? i : j]);
          lo = mob_.oil(sw[dp + go >= 0 ? i : j]);
        }
        sys_c_[e] = T[e] * (lw + lo);
        sys_beta_[e] = T[e] * (lw * gw + lo * go);
      }
    }
    const double g = pb_.gravity ? pb_.g : 0.0;
    for (size_t k = 0; k < conn_.size(); ++k) {
      const Index w = conn_[k][0];
      const size_t s = static_cast<size_t>(conn_[k][1]);
      const Index n = wells_[w].nodes[s];
      const double c = wells_[w].index[s] * mob_.total(sw[n]);
      const double rho = flowing_fw_[w] * pb_.rho_w + (1 - flowing_fw_[w]) * pb_.rho_o;
      sys_c_[ne_ + k] = c;
      sys_beta_[ne_ + k] = -c * rho * g * (z_ref_[w] - m_.points[n].z);  // flux n -> well
    }
    std::copy(sys_q_.begin(), sys_q_.end(), q_eff_.begin());
    for (size_t w = 0; w < wells_.size(); ++w)
      if (virtual_[w] != kNone && control_[w] == WellControl::Rate)
        q_eff_[virtual_[w]] = (wells_[w].injector ? 1.0 : -1.0) * reservoir_rate(w);
    const auto& edges = system().edges;
    for (size_t e = 0; e < edges.size(); ++e) {
      if (sys_beta_[e] == 0) continue;
      q_eff_[edges[e][0]] -= sys_beta_[e];
      q_eff_[edges[e][1]] += sys_beta_[e];
    }
  }

  const TetMesh& m_;
  const DualMesh& d_;
  const FlowProblem& pb_;
  const Mobility& mob_;
  const PhaseProperties& ph_;
  Fields& f_;
  FlowResult& r_;
  size_t np_, ne_;
  std::vector<FlowWell> wells_;
  std::vector<char> perforated_;
  std::vector<Index> virtual_;              // per well: its node in the system (Peaceman), or kNone
  std::vector<std::array<Index, 2>> conn_;  // per connection edge (after the dual's): well, node of the well
  DualMesh aug_;                            // the system's edges where there are Peaceman wells
  std::vector<double> sys_dir_, sys_q_, sys_c_, sys_beta_, q_eff_, p_;
  std::vector<WellControl> control_;
  std::vector<double> flowing_fw_, bhp_, z_ref_;
  Index reference_node_ = kNone;
  bool phases_ = false;
};

// Accumulates the production of the wells and the field per step, and writes the report rows.
class ProductionLog {
 public:
  ProductionLog(const FlowProblem& pb, const FlowSystem& sys, size_t np) : pb_(pb), sys_(sys) {
    const auto& wells = sys.wells();
    cum_.resize(wells.size() + 1);
    owner_.assign(np, kNone);
    for (size_t w = 0; w < wells.size(); ++w)
      for (Index n : wells[w].nodes)
        if (owner_[n] == kNone) owner_[n] = static_cast<Index>(w);
    step_.resize(wells.size() + 1);
  }
  // The step [t - dt, t]: ext and the per-node produced water of the transport.
  void step(double t, double dt, const std::vector<double>& ext, const std::vector<double>& produced,
            FlowResult& r) {
    for (auto& s : step_) s = Volumes{};
    Volumes& field = step_.back();
    for (size_t i = 0; i < ext.size(); ++i) {
      Volumes v;
      v.injected = (pb_.inflow[i] + std::max(0.0, ext[i])) * dt;
      v.liquid = std::max(0.0, -ext[i]) * dt;
      v.water = produced[i];
      field += v;
      if (owner_[i] != kNone) step_[owner_[i]] += v;
    }
    for (size_t k = 0; k < step_.size(); ++k) cum_[k] += step_[k];
    dt_ = dt;
    // Breakthrough: the producers' water cut (the field's produced water over its liquid).
    const double wc = field.liquid > 0 ? std::clamp(field.water / field.liquid, 0.0, 1.0) : 0.0;
    if (std::isnan(r.water_breakthrough_s) && wc >= pb_.breakthrough_water_cut) {
      const double a = (pb_.breakthrough_water_cut - last_wc_) / (wc - last_wc_);
      r.water_breakthrough_s = (t - dt) + std::clamp(a, 0.0, 1.0) * dt;
    }
    last_wc_ = wc;
  }
  void report(double t, FlowResult& r) const {
    ProductionReport rep;
    rep.time = t;
    const auto& wells = sys_.wells();
    for (size_t w = 0; w <= wells.size(); ++w) {
      WellReport x;
      if (w < wells.size()) {
        x.name = wells[w].name;
        x.injector = wells[w].injector;
        x.model = wells[w].model;
        x.control = sys_.control(w);
        x.bhp = sys_.bhp(w);
      } else {
        x.name = "FIELD";
      }
      fill(step_[w], cum_[w], x);
      (w < wells.size() ? rep.wells.emplace_back() : rep.field) = x;
    }
    r.production.push_back(std::move(rep));
  }

 private:
  struct Volumes {  // reservoir volumes [m^3]
    double injected = 0, liquid = 0, water = 0;
    Volumes& operator+=(const Volumes& o) {
      injected += o.injected;
      liquid += o.liquid;
      water += o.water;
      return *this;
    }
  };
  void fill(const Volumes& s, const Volumes& c, WellReport& x) const {
    const double bw = pb_.b_w, bo = pb_.b_o;
    const double water = std::clamp(s.water, 0.0, s.liquid), oil = s.liquid - water;
    x.water_rate = dt_ > 0 ? water / bw / dt_ : 0.0;
    x.oil_rate = dt_ > 0 ? oil / bo / dt_ : 0.0;
    x.injection_rate = dt_ > 0 ? s.injected / bw / dt_ : 0.0;
    x.water_cut = x.water_rate + x.oil_rate > 0 ? x.water_rate / (x.water_rate + x.oil_rate) : 0.0;
    const double cw = std::clamp(c.water, 0.0, c.liquid);
    x.cum_water = cw / bw;
    x.cum_oil = (c.liquid - cw) / bo;
    x.cum_injected = c.injected / bw;
  }
  const FlowProblem& pb_;
  const FlowSystem& sys_;
  std::vector<Index> owner_;
  std::vector<Volumes> step_, cum_;
  double dt_ = 0, last_wc_ = 0;
};

}  // namespace

FlowResult run_impes(const TetMesh& m, const DualMesh& d, const FlowProblem& pb,
                     const std::function<void(const FlowSnapshot&)>& snapshot) {
  const size_t np = m.points.size();
  SBRM_CHECK(pb.dirichlet.size() == np && pb.inflow.size() == np, "boundary data must be given per node");
  SBRM_CHECK(pb.porosity.size() == m.tets.size(), "one porosity per tet is needed");
  SBRM_REQUIRE(pb.end_time > 0, "the simulated time must be positive (simulation.end_time)");
  SBRM_REQUIRE(pb.initial_sw_node.empty() || pb.initial_sw_node.size() == np,
               "initial saturations must be given per node");
  const Mobility mob{pb.relperm, pb.mu_w, pb.mu_o};
  PhaseProperties ph;
  ph.mobility = mob;
  ph.gravity = pb.gravity;
  ph.rho_w = pb.rho_w;
  ph.rho_o = pb.rho_o;
  ph.g = pb.g;
  ph.pc_entry = pb.pc_entry;
  ph.pc_max = pb.pc_max;
  FlowResult r;
  Fields f(m, d, pb);
  r.wrong_sign = count_wrong_sign_edges(m, d, f.trans);
  std::vector<double>& sw = r.sw;
  if (pb.initial_sw_node.empty())
    sw.assign(np, pb.initial_sw);
  else
    sw = pb.initial_sw_node;
  std::vector<double>& p = r.pressure;
  p.assign(np, 0.0);
  FlowSystem sys(m, d, pb, mob, ph, f, r);
  r.wells = sys.wells();
  r.phase_upwinding = sys.phases();
  for (size_t i = 0; i < np; ++i)
    if (!std::isnan(sys.dirichlet()[i])) p[i] = sys.dirichlet()[i];
  auto ps = std::make_unique<PressureSolver>(sys.system(), sys.dirichlet());
  ps->set_tolerance(pb.solver_tolerance);
  const auto t_choice = Clock::now();
  const LinearSolverChoice choice =
      pb.linear_solver == LinearSolver::Auto
          ? choose_linear_solver(ps->analyse_structure(), amg_built())
          : LinearSolverChoice{pb.linear_solver, "chosen in the model (simulation.linear_solver)"};
  ps->set_method(choice.solver);
  r.linear_solver = choice.solver;
  r.linear_solver_reason = choice.reason;
  r.pressure_s += since(t_choice);  // the structure analysis of auto
  double in_place0 = 0;
  for (size_t i = 0; i < np; ++i) in_place0 += f.pore[i] * sw[i];
  TransportOptions to = pb.transport;
  to.cfl = pb.cfl;
  std::unique_ptr<SaturationTransport> transport;
  std::unique_ptr<PhaseTransport> phase_transport;
  if (sys.phases()) {
    phase_transport = std::make_unique<PhaseTransport>(m, d, f.trans, f.pore, pb.inflow, ph, pb.cfl);
    r.transport = TransportScheme::FirstOrder;
    r.time_stepping = TimeStepping::Explicit;
  } else {
    transport = std::make_unique<SaturationTransport>(m, d, f.pore, pb.inflow, FractionalFlow::of(mob), to);
    r.transport = to.scheme;
    r.time_stepping = to.stepping;
  }
  ProductionLog production(pb, sys, np);
  sys.update_flowing(sw);
  if (snapshot) snapshot({0.0, &p, &sw});
  int next_output = 1;
  double t = 0;
  bool first = true;
  bool rebuilt = false;
  while (t < pb.end_time * (1 - 1e-14)) {
    for (size_t i = 0; i < np; ++i) {
      f.fw[i] = mob.fw(sw[i]);
      f.lam[i] = mob.total(sw[i]);
    }
    // With a fixed pressure the fluxes of the first solve are kept.
    if (first || !pb.fixed_pressure) {
      for (size_t round = 0;; ++round) {
        sys.solve(*ps, first, sw);
        if (!sys.switch_controls(t)) break;
        if (round > 2 * sys.wells().size())
          throw NotConverged(
              fmt::format("the well controls keep switching within one step at t = {:.6g} s "
                          "(each well's rate and pressure limits exclude each other?)",
                          t));
        ps = std::make_unique<PressureSolver>(sys.system(), sys.dirichlet());
        ps->set_tolerance(pb.solver_tolerance);
        ps->set_method(choice.solver);
        rebuilt = true;
      }
      if (transport) {
        transport->set_flow(f.flux, f.ext);
        r.implicit_nodes = std::max(r.implicit_nodes, transport->implicit_nodes());
        r.cyclic_blocks = std::max(r.cyclic_blocks, transport->cyclic_blocks());
        if (first) r.median_throughput_s = transport->median_throughput_time();
      } else {
        phase_transport->set_flow(f.flux, f.ext);
      }
      first = false;
    }
    const auto t1 = Clock::now();
    const double t_out = pb.end_time * next_output / pb.outputs;
    double cap = pb.end_time - t;
    if (t + cap > t_out) cap = t_out - t;
    const TransportStep st = transport ? transport->advance(sw, cap) : phase_transport->advance(sw, cap);
    t += st.dt;
    ++r.steps;
    r.implicit_sweeps += st.implicit_sweeps;
    r.injected += st.injected;
    r.produced += st.produced;
    production.step(t, st.dt, f.ext,
                    transport ? transport->produced_water() : phase_transport->produced_water(), r);
    sys.update_flowing(sw);
    double in_place = 0;
    for (size_t i = 0; i < np; ++i) {
      r.sw_min = std::min(r.sw_min, sw[i]);
      r.sw_max = std::max(r.sw_max, sw[i]);
      in_place += f.pore[i] * sw[i];
    }
    r.in_place_change = in_place - in_place0;
    // Relative to the water in the system: the larger of the water injected and the water in
    // place at the start (a closed model injects only rounding).
    const double scale = std::max(r.injected, in_place0);
    if (scale > 0)
      r.mass_balance_rel =
          std::max(r.mass_balance_rel, std::abs(r.injected - r.produced - r.in_place_change) / scale);
    // Debug builds assert the balance and the bounds at every step (a failure is a bug: internal).
    SBRM_DEBUG_CHECK(r.mass_balance_rel <= 1e-11, "the water balance is off by more than 1e-11");
    SBRM_DEBUG_CHECK(r.sw_min >= pb.relperm.swi - 1e-9 && r.sw_max <= 1 + 1e-9, "S_w left [S_iw, 1]");
    r.transport_s += since(t1);
    if (t >= t_out * (1 - 1e-14)) {
      if (snapshot) snapshot({t, &p, &sw});
      production.report(t, r);
      ++next_output;
    }
    if (pb.progress) pb.progress({t, pb.end_time, r.steps});
    if (r.steps > 10000000)
      throw NotConverged("more than 10 million time steps; the explicit step has collapsed");
  }
  r.time = t;
  r.solver = ps->description();
  if (pb.linear_solver == LinearSolver::Auto) r.solver += " (auto)";
  if (ps->fallback_used()) r.solver += " (with SimplicialLDLT where CG failed)";
  if (rebuilt) r.solver += " (rebuilt at the well switches)";
  return r;
}

std::vector<Vec3> tet_velocities(const TetMesh& m, const FlowProblem& pb, const std::vector<double>& p,
                                 const std::vector<double>& sw) {
  const Mobility mob{pb.relperm, pb.mu_w, pb.mu_o};
  PhaseProperties ph;
  ph.mobility = mob;
  ph.pc_entry = pb.pc_entry;
  ph.pc_max = pb.pc_max;
  std::vector<Vec3> u(m.tets.size());
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const auto& v = m.tets[t];
    const auto g = p1_gradients(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
    Vec3 grad, grad_pc;
    double s = 0;
    for (int k = 0; k < 4; ++k) {
      grad += p[v[k]] * g[k];
      s += 0.25 * sw[v[k]];
    }
    if (ph.capillary())
      for (int k = 0; k < 4; ++k) grad_pc += ph.pc(sw[v[k]]) * g[k];
    const double lw = mob.water(s), lo = mob.oil(s), lam = lw + lo;
    // -K (lambda_t grad p_o - lambda_w grad p_c + (lambda_w rho_w + lambda_o rho_o) g e_z)
    Vec3 a = lam * grad - lw * grad_pc;
    if (pb.gravity) a.z += (lw * pb.rho_w + lo * pb.rho_o) * pb.g;
    u[t] = {-pb.k.kh[t] * a.x, -pb.k.kh[t] * a.y, -pb.k.kv[t] * a.z};
  }
  return u;
}

}  // namespace sbrm
