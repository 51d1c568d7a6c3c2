// The simulation stage of sbrm simulate / run: boundary conditions from the model, the dual
// mesh, IMPES and the report's entries. Its files (solution.pvd + VTUs, production.csv/.svg,
// profile.csv/.svg) are written by apps/report/simulation_outputs.cpp.

#include "apps/stages/simulation.hpp"

#include <fmt/format.h>
#include <fmt/os.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "core/error.hpp"
#include "core/io/vtu_writer.hpp"
#include "core/units.hpp"
#include "solver/buckley_leverett.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/impes.hpp"

namespace sbrm::app {

namespace {

// The flow problem on the mesh: K and porosity per tet from the regions, the wells' and the outlet's
// fixed pressures, the inflow through a surface, the fluids and the numerics.
FlowProblem flow_problem(const Model& m, const TetMesh& tm, const std::vector<std::vector<Index>>& well_nodes,
                         const DualMesh& dual, BoundaryCounts& counts) {
  const SimulationOptions& so = m.simulation;
  FlowProblem pb;
  const size_t np = tm.points.size();
  for (int r : tm.tet_region) {
    pb.k.kh.push_back(m.regions[r].kh_md * kMilliDarcy);
    pb.k.kv.push_back(m.regions[r].kh_md * m.regions[r].kv_kh * kMilliDarcy);
    pb.porosity.push_back(m.regions[r].porosity);
  }
  pb.dirichlet.assign(np, std::numeric_limits<double>::quiet_NaN());
  pb.inflow.assign(np, 0.0);
  for (size_t w = 0; w < well_nodes.size(); ++w) {
    const WellDef& wd = m.wells[w];
    FlowWell fw;
    fw.name = wd.name;
    fw.injector = wd.kind == WellKind::Injector;
    fw.model = wd.model == WellModelKind::Dirichlet ? WellModel::Dirichlet : WellModel::Peaceman;
    fw.nodes = well_nodes[w];
    fw.pressure = wd.pressure_bar * kBar;  // NaN stays NaN
    fw.rate = wd.rate_m3_day / 86400.0;
    fw.surface_rate = wd.surface_rate;
    fw.radius = wd.radius_m;
    fw.skin = wd.skin;
    if (fw.model == WellModel::Dirichlet)
      for (Index n : well_nodes[w]) pb.dirichlet[n] = fw.pressure;
    pb.wells.push_back(std::move(fw));
  }
  // Initial saturation per node where a region sets its own: the pore-volume-weighted mean of the
  // regions around the node (the water in place is that of the regions).
  if (std::any_of(m.regions.begin(), m.regions.end(), [](const RegionDef& r) { return r.initial_sw; })) {
    std::vector<double> water(np, 0.0), pore(np, 0.0);
    for (size_t t = 0; t < tm.tets.size(); ++t) {
      const auto& v = tm.tets[t];
      const RegionDef& r = m.regions[tm.tet_region[t]];
      const double pv =
          0.25 * r.porosity *
          std::abs(tet_volume(tm.points[v[0]], tm.points[v[1]], tm.points[v[2]], tm.points[v[3]]));
      for (Index k : v) {
        pore[k] += pv;
        water[k] += pv * r.initial_sw.value_or(so.initial_sw);
      }
    }
    pb.initial_sw_node.resize(np);
    for (size_t i = 0; i < np; ++i) pb.initial_sw_node[i] = pore[i] > 0 ? water[i] / pore[i] : so.initial_sw;
  }
  pb.b_w = so.fvf_water;
  pb.b_o = so.fvf_oil;
  pb.gravity = so.gravity;
  pb.rho_w = so.density_water;
  pb.rho_o = so.density_oil;
  pb.pc_entry = so.capillary_entry_bar * kBar;
  pb.pc_max = so.capillary_max_bar * kBar;
  pb.breakthrough_water_cut = so.breakthrough_water_cut;
  // The model reader checked the names against the patches and sides: each one is a mesh surface.
  auto surface_id = [&](const std::string& name) {
    const auto it = std::find(tm.surface_names.begin(), tm.surface_names.end(), name);
    SBRM_CHECK(it != tm.surface_names.end(), "surface '" << name << "' is not a surface of the mesh");
    return static_cast<SurfaceId>(it - tm.surface_names.begin());
  };
  if (!so.outlet_surface.empty()) {
    const SurfaceId s = surface_id(so.outlet_surface);
    for (const auto& b : dual.boundary)
      if (b.surface == s && std::isnan(pb.dirichlet[b.node])) {
        pb.dirichlet[b.node] = so.outlet_pressure_bar * kBar;
        ++counts.outlet_nodes;
      }
  }
  if (!so.inflow_surface.empty()) {
    const SurfaceId s = surface_id(so.inflow_surface);
    for (const auto& b : dual.boundary)
      if (b.surface == s) {
        pb.inflow[b.node] += so.inflow_velocity * norm(b.area);
        counts.inflow_area += norm(b.area);
        ++counts.inflow_nodes;
      }
  }
  pb.mu_w = so.viscosity_water_cp * kCentiPoise;
  pb.mu_o = so.viscosity_oil_cp * kCentiPoise;
  pb.relperm = {so.swi, so.brooks_corey_lambda};
  pb.initial_sw = so.initial_sw;
  pb.end_time = so.end_time_s;
  pb.fixed_pressure = so.fixed_pressure;
  pb.linear_solver = parse_linear_solver(so.linear_solver);  // the model keeps the name (core has no solver)
  pb.cfl = so.cfl;
  pb.transport.scheme = parse_transport_scheme(so.transport);
  pb.transport.stepping = parse_time_stepping(so.time_stepping);
  pb.transport.implicit_below = so.implicit_below;
  pb.transport.max_saturation_change = so.max_saturation_change;
  pb.outputs = so.outputs;

  return pb;
}

// Per well: its model, nodes, well index and the state at the end.
nlohmann::ordered_json wells_json(const FlowResult& fr) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  const WellReport* last = nullptr;
  for (size_t w = 0; w < fr.wells.size(); ++w) {
    const FlowWell& fw = fr.wells[w];
    if (!fr.production.empty()) last = &fr.production.back().wells[w];
    nlohmann::ordered_json j;
    j["name"] = fw.name;
    j["type"] = fw.injector ? "injector" : "producer";
    j["model"] = to_string(fw.model);
    j["nodes"] = fw.nodes.size();
    if (fw.model == WellModel::Peaceman) {
      double wi = 0, len = 0, lo = INFINITY, hi = 0;
      for (size_t s = 0; s < fw.nodes.size(); ++s) {
        wi += fw.index[s];
        len += fw.length[s];
        lo = std::min(lo, fw.r_o[s]);
        hi = std::max(hi, fw.r_o[s]);
      }
      j["radius_m"] = fw.radius;
      j["skin"] = fw.skin;
      j["well_index_m3"] = wi;
      j["perforated_length_m"] = len;
      j["equivalent_radius_m"] = {{"min", lo}, {"max", hi}};
    }
    if (last) {
      j["control"] = fw.model == WellModel::Dirichlet ? "dirichlet" : to_string(last->control);
      j["bhp_bar"] = last->bhp / kBar;
      j["cum_water_sm3"] = last->cum_water;
      j["cum_oil_sm3"] = last->cum_oil;
      j["cum_water_injected_sm3"] = last->cum_injected;
      j["water_cut"] = last->water_cut;
    }
    a.push_back(j);
  }
  return a;
}

// The field's end figures and the breakthrough.
nlohmann::ordered_json production_json(const FlowResult& fr) {
  nlohmann::ordered_json j;
  const double bt = fr.water_breakthrough_s;
  j["water_breakthrough_time_s"] =
      std::isnan(bt) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(bt);
  j["water_breakthrough_time_days"] =
      std::isnan(bt) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(bt / 86400);
  if (!fr.production.empty()) {
    const WellReport& f = fr.production.back().field;
    j["field_cum_oil_sm3"] = f.cum_oil;
    j["field_cum_water_sm3"] = f.cum_water;
    j["field_cum_water_injected_sm3"] = f.cum_injected;
    j["field_water_cut"] = f.water_cut;
    j["field_oil_rate_sm3_per_day"] = f.oil_rate * 86400;
    j["field_water_rate_sm3_per_day"] = f.water_rate * 86400;
  }
  j["report_times"] = fr.production.size();
  return j;
}

nlohmann::ordered_json flow_json(const FlowResult& fr, const TetMesh& tm,
                                 const std::vector<std::vector<Index>>& well_nodes,
                                 const BoundaryCounts& counts) {
  nlohmann::ordered_json j;
  j["steps"] = fr.steps;
  j["pressure_solves"] = fr.pressure_solves;
  j["time_s"] = fr.time;
  j["mass_balance_rel"] = fr.mass_balance_rel;
  j["water_injected_m3"] = fr.injected;
  j["water_produced_m3"] = fr.produced;
  j["water_in_place_change_m3"] = fr.in_place_change;
  j["sw_min"] = fr.sw_min;
  j["sw_max"] = fr.sw_max;
  j["pressure_solver"] = fr.solver;
  j["linear_solver"] = to_string(fr.linear_solver);
  j["linear_solver_reason"] = fr.linear_solver_reason;
  j["pressure_residual_max"] = fr.max_pressure_residual;
  j["pressure_iterations_max"] = fr.max_solver_iterations;
  j["transport"] = to_string(fr.transport);
  j["time_stepping"] = to_string(fr.time_stepping);
  j["implicit_nodes"] = fr.implicit_nodes;
  j["implicit_cyclic_blocks"] = fr.cyclic_blocks;
  j["implicit_sweeps"] = fr.implicit_sweeps;
  j["median_throughput_time_s"] = fr.median_throughput_s;
  j["dirichlet_nodes"] = {{"wells",
                           [&] {
                             size_t n = 0;
                             for (const auto& w : fr.wells)
                               if (w.model == WellModel::Dirichlet) n += w.nodes.size();
                             return n;
                           }()},
                          {"outlet", counts.outlet_nodes}};
  (void)well_nodes;
  j["phase_upwinding"] = fr.phase_upwinding;
  j["wells"] = wells_json(fr);
  j["production"] = production_json(fr);
  nlohmann::ordered_json ev = nlohmann::ordered_json::array();
  for (const WellEvent& e : fr.well_events)
    ev.push_back({{"time_s", e.time},
                  {"well", e.well},
                  {"from", to_string(e.from)},
                  {"to", to_string(e.to)},
                  {"why", e.why}});
  j["well_events"] = ev;
  j["inflow"] = {{"nodes", counts.inflow_nodes}, {"area_m2", counts.inflow_area}};
  nlohmann::ordered_json dj;
  dj["edges"] = fr.wrong_sign.edges;
  dj["wrong_sign_edges"] = fr.wrong_sign.total;
  nlohmann::ordered_json per = nlohmann::ordered_json::array();
  for (size_t r = 0; r < fr.wrong_sign.per_region.size(); ++r)
    per.push_back({{"region", tm.region_names[r]}, {"wrong_sign_edges", fr.wrong_sign.per_region[r]}});
  dj["wrong_sign_edges_per_region"] = per;
  j["dual"] = dj;

  return j;
}

// The L1 error against it.
void buckley_leverett(const Model& m, const TetMesh& tm, const DualMesh& dual, const FlowProblem& pb,
                      const FlowResult& fr, nlohmann::ordered_json& j) {
  const size_t np = tm.points.size();
  const BuckleyLeverett bl = buckley_leverett_case(m, pb);
  const double area = (m.box.max.y - m.box.min.y) * (m.box.max.z - m.box.min.z);
  double l1 = 0;
  for (size_t i = 0; i < np; ++i)
    l1 += dual.cv_volume[i] * std::abs(fr.sw[i] - bl.saturation(tm.points[i].x - m.box.min.x, fr.time));
  l1 /= area;
  j["l1_error_m"] = l1;
  j["buckley_leverett"] = {{"front_saturation", bl.front_saturation()},
                           {"front_position_m", bl.front_position(fr.time)},
                           {"cross_section_m2", area}};
}

}  // namespace

// Buckley-Leverett: where the model is a 1D displacement from an inflow face to an outlet face (no
// wells), the analytical solution along x.
bool is_buckley_leverett(const Model& m) {
  return m.wells.empty() && !m.simulation.inflow_surface.empty() && !m.simulation.outlet_surface.empty();
}
BuckleyLeverett buckley_leverett_case(const Model& m, const FlowProblem& pb) {
  const SimulationOptions& so = m.simulation;
  BrooksCorey bc{so.swi, so.brooks_corey_lambda};
  BuckleyLeverettCase c;
  c.krw = [bc](double s) { return bc.krw(s); };
  c.kro = [bc](double s) { return bc.kro(s); };
  c.mu_w = pb.mu_w;
  c.mu_o = pb.mu_o;
  c.s_initial = so.initial_sw;
  c.velocity = so.inflow_velocity;
  c.porosity = m.regions[0].porosity;
  return BuckleyLeverett(c);
}
SimulationRun prepare_simulation(const Model& m, const TetMesh& tm,
                                 const std::vector<std::vector<Index>>& well_nodes,
                                 nlohmann::ordered_json& timings) {
  const SimulationOptions& so = m.simulation;
  if (!(so.end_time_s > 0))
    throw InvalidInput(
        {{so.where.file.empty() ? SourceLocation{m.file, 0, 0} : so.where, "simulation options",
          "no simulated time: expected simulation.end_time in seconds"}});
  const auto t0 = Clock::now();
  SimulationRun run;
  run.dual = build_dual_mesh(tm);
  timings["dual_mesh_s"] = seconds_since(t0);
  // Snapped CGAL well nodes can repeat: the first of each is kept, in the order along the well.
  run.well_nodes = well_nodes;
  for (auto& nodes : run.well_nodes) {
    std::vector<Index> seen = nodes, kept;
    std::sort(seen.begin(), seen.end());
    std::vector<char> used(seen.size(), 0);
    for (Index n : nodes) {
      const auto k = static_cast<size_t>(std::lower_bound(seen.begin(), seen.end(), n) - seen.begin());
      if (!used[k]) kept.push_back(n);
      used[k] = 1;
    }
    nodes = std::move(kept);
  }
  run.problem = flow_problem(m, tm, run.well_nodes, run.dual, run.counts);
  return run;
}

namespace {

// The work of a run against simulation.max_steps, before it is done: the steps so far and the
// steps the run needs at the pace so far (checked from the 50th step on, with a factor of 2 for
// steps that grow). Throws InvalidInput at max_steps (or the simulation block) with the remedy.
void check_work(const Model& m, const FlowProgress& p) {
  const SimulationOptions& so = m.simulation;
  const double frac = p.end_time > 0 ? p.time / p.end_time : 1.0;
  const double projected = frac > 0 ? static_cast<double>(p.steps) / frac : HUGE_VAL;
  const bool over = static_cast<double>(p.steps) > so.max_steps;
  if (!over && (p.steps < 50 || projected <= 2.0 * so.max_steps)) return;
  const SourceLocation where = !so.max_steps_where.file.empty() ? so.max_steps_where
                               : so.where.file.empty()          ? SourceLocation{m.file, 0, 0}
                                                                : so.where;
  throw InvalidInput(
      {{where, "simulation options",
        fmt::format("the run {} {} steps to reach t = {:.6g} s of end_time {:.6g} s ({:.3g}%){}, more than "
                    "max_steps = {}; expected a run within it: raise simulation.max_steps, shorten end_time, "
                    "or take longer steps (cfl up to 1, time_stepping: adaptive or implicit, a coarser mesh "
                    "where the control volumes are tiny)",
                    over ? "took" : "needs about",
                    over ? p.steps : static_cast<size_t>(std::min(projected, 1e18)), p.time, p.end_time,
                    100 * frac, over ? "" : fmt::format(" ({} so far)", p.steps), so.max_steps)}});
}

// No result of a run is NaN or infinite: a value that is not finite means the run broke down.
void check_finite(const FlowResult& fr) {
  for (size_t i = 0; i < fr.sw.size(); ++i)
    if (!std::isfinite(fr.sw[i]) || !std::isfinite(fr.pressure[i]))
      throw NotConverged(fmt::format("the simulation broke down: node {} has a {} that is not finite", i,
                                     std::isfinite(fr.sw[i]) ? "pressure" : "saturation"));
  for (const ProductionReport& r : fr.production)
    for (const WellReport& w : r.wells)
      if ((w.model == WellModel::Peaceman && !std::isfinite(w.bhp)) || !std::isfinite(w.water_rate) ||
          !std::isfinite(w.oil_rate) || !std::isfinite(w.cum_water) || !std::isfinite(w.cum_oil))
        throw NotConverged(
            fmt::format("the simulation broke down: well '{}' has a bottom-hole pressure or a rate "
                        "that is not finite at t = {:.6g} s (a rate or pressure no well can hold?)",
                        w.name, r.time));
  if (!std::isfinite(fr.mass_balance_rel) || !std::isfinite(fr.injected) || !std::isfinite(fr.produced))
    throw NotConverged("the simulation broke down: its water balance is not finite");
}

}  // namespace

void run_simulation(SimulationRun& run, const Model& m, const TetMesh& tm, nlohmann::ordered_json& timings,
                    const std::function<void(const FlowSnapshot&)>& snapshot) {
  const auto t0 = Clock::now();
  const std::function<void(const FlowProgress&)> shown = run.problem.progress;
  run.problem.progress = [&m, shown](const FlowProgress& p) {
    if (shown) shown(p);
    check_work(m, p);
  };
  run.result = run_impes(tm, run.dual, run.problem, snapshot);
  run.problem.progress = shown;
  const FlowResult& fr = run.result;
  check_finite(fr);
  timings["simulation_s"] = seconds_since(t0);
  timings["pressure_solves_s"] = fr.pressure_s;
  timings["transport_s"] = fr.transport_s;
  run.report = flow_json(fr, tm, run.well_nodes, run.counts);
  if (is_buckley_leverett(m)) buckley_leverett(m, tm, run.dual, run.problem, fr, run.report);
}

}  // namespace sbrm::app
