// The simulation stage of sbrm simulate / run: boundary conditions from the model, the dual
// mesh, IMPES, and the outputs (solution.pvd + VTUs, profile.csv/.svg, report entries).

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

#include "apps/report/pictures.hpp"
#include "core/error.hpp"
#include "core/io/vtu_writer.hpp"
#include "solver/buckley_leverett.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/impes.hpp"

namespace sbrm::app {

namespace {
constexpr double kMilliDarcy = 9.869233e-16;  // m^2
constexpr double kBar = 1e5;                  // Pa
constexpr double kCentiPoise = 1e-3;          // Pa s
}  // namespace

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

// Snapshots: solution_NNNN.vtu, and solution.pvd listing them.
class SnapshotWriter {
 public:
  SnapshotWriter(OutputDir& out, const TetMesh& tm, const FlowProblem& pb) : out_(out), tm_(tm), pb_(pb) {}
  void operator()(const FlowSnapshot& s) {
    const std::string name = fmt::format("solution_{:04d}.vtu", written_.size());
    VtuMesh v;
    v.points = tm_.points;
    for (const auto& t : tm_.tets) v.add_cell(kVtkTetra, {t[0], t[1], t[2], t[3]});
    std::vector<double> pbar(s.pressure->begin(), s.pressure->end());
    for (double& x : pbar) x /= kBar;
    v.point_fields.push_back(real_field("pressure_bar", std::move(pbar)));
    v.point_fields.push_back(real_field("sw", *s.sw));
    std::vector<double> u;
    for (const Vec3& x : tet_velocities(tm_, pb_, *s.pressure, *s.sw)) u.insert(u.end(), {x.x, x.y, x.z});
    v.cell_fields.push_back(real_field("velocity_m_per_s", std::move(u), 3));
    v.cell_fields.push_back(
        int_field("region", std::vector<std::int32_t>(tm_.tet_region.begin(), tm_.tet_region.end())));
    write_vtu(out_.file(name), v);
    written_.emplace_back(s.time, name);
  }
  void write_pvd() {
    auto pvd = fmt::output_file(out_.file("solution.pvd").string());
    pvd.print("<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n");
    for (const auto& [time, name] : written_)
      pvd.print("    <DataSet timestep=\"{}\" file=\"{}\"/>\n", time, name);
    pvd.print("  </Collection>\n</VTKFile>\n");
    pvd.close();
  }

 private:
  OutputDir& out_;
  const TetMesh& tm_;
  const FlowProblem& pb_;
  std::vector<std::pair<double, std::string>> written_;
};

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

// production.csv: a row per well and the field at every report time.
std::string production_csv(const FlowResult& fr) {
  fmt::memory_buffer b;
  fmt::format_to(
      std::back_inserter(b),
      "time_s,time_days,well,kind,control,bhp_bar,water_rate_sm3_per_day,oil_rate_sm3_per_day,"
      "water_injection_rate_sm3_per_day,water_cut,cum_water_sm3,cum_oil_sm3,cum_water_injected_sm3\n");
  auto row = [&](double t, const WellReport& x, const char* kind, const char* control) {
    fmt::format_to(std::back_inserter(b), "{},{},{},{},{},{},{},{},{},{},{},{},{}\n", t, t / 86400, x.name,
                   kind, control, std::isnan(x.bhp) ? std::string() : fmt::format("{}", x.bhp / kBar),
                   x.water_rate * 86400, x.oil_rate * 86400, x.injection_rate * 86400, x.water_cut,
                   x.cum_water, x.cum_oil, x.cum_injected);
  };
  for (const ProductionReport& r : fr.production) {
    for (const WellReport& x : r.wells)
      row(r.time, x, x.injector ? "injector" : "producer",
          x.model == WellModel::Dirichlet ? "dirichlet" : to_string(x.control));
    row(r.time, r.field, "field", "");
  }
  return fmt::to_string(b);
}

// production.svg: the producers' and the field's water cut, and the field's rates, over time.
std::string production_svg(const FlowResult& fr) {
  const double W = 720, H = 560, L = 70, R = 150, T = 40, gap = 60;
  const double ph = (H - T - gap - 40) / 2;  // panel height
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(
      out,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      W, H);
  fmt::format_to(out, "<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">Production</text>\n",
                 W / 2);
  const double tmax = fr.production.empty() ? 1.0 : fr.production.back().time / 86400;
  double rmax = 0;
  for (const auto& r : fr.production)
    rmax = std::max({rmax, r.field.oil_rate, r.field.water_rate, r.field.injection_rate});
  rmax = rmax > 0 ? rmax * 86400 * 1.05 : 1.0;
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                           "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
  auto X = [&](double d) { return L + d / tmax * (W - L - R); };
  auto panel = [&](double top, const std::string& ylabel, double ymax) {
    fmt::format_to(out,
                   "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>\n", L,
                   top, W - L - R, ph);
    for (int k = 0; k <= 4; ++k) {
      fmt::format_to(out, "<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:.3g}</text>\n", L - 6,
                     top + ph - k * ph / 4 + 4, ymax * k / 4);
      fmt::format_to(out, "<text x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{:.3g}</text>\n",
                     X(tmax * k / 4), top + ph + 16, tmax * k / 4);
    }
    fmt::format_to(
        out,
        "<text x=\"16\" y=\"{:.1f}\" transform=\"rotate(-90 16 {:.1f})\" text-anchor=\"middle\">{}</text>\n",
        top + ph / 2, top + ph / 2, escape(ylabel));
  };
  auto line = [&](double top, double ymax, const std::function<double(const ProductionReport&)>& y,
                  const char* colour, const std::string& label, int k) {
    std::string d;
    for (const auto& r : fr.production)
      d += fmt::format("{}{:.1f},{:.1f}", d.empty() ? "M" : " L", X(r.time / 86400),
                       top + ph - std::clamp(y(r) / ymax, 0.0, 1.0) * ph);
    if (!d.empty())
      fmt::format_to(out, "<path d=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"/>\n", d, colour);
    fmt::format_to(out, "<text x=\"{}\" y=\"{:.1f}\" fill=\"{}\">{}</text>\n", W - R + 8, top + 14 + 16 * k,
                   colour, escape(label));
  };
  const double top1 = T, top2 = T + ph + gap;
  panel(top1, "water cut", 1.0);
  int k = 0;
  for (size_t w = 0; w < fr.wells.size(); ++w)
    if (!fr.wells[w].injector)
      line(
          top1, 1.0, [w](const ProductionReport& r) { return r.wells[w].water_cut; }, colours[k % 8],
          fr.wells[w].name, k),
          ++k;
  line(
      top1, 1.0, [](const ProductionReport& r) { return r.field.water_cut; }, "black", "field", k);
  panel(top2, "field rates [sm3/day]", rmax);
  line(
      top2, rmax, [](const ProductionReport& r) { return r.field.oil_rate * 86400; }, "#2ca02c", "oil", 0);
  line(
      top2, rmax, [](const ProductionReport& r) { return r.field.water_rate * 86400; }, "#1f77b4", "water",
      1);
  line(
      top2, rmax, [](const ProductionReport& r) { return r.field.injection_rate * 86400; }, "#d62728",
      "water injected", 2);
  fmt::format_to(out, "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">time [days]</text>\n</svg>\n",
                 (L + W - R) / 2, H - 8);
  return fmt::to_string(b);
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

// Progress of a simulation on stderr, from kProgressAfter seconds on: on a terminal one line
// refreshed in place at most every 0.2 s, otherwise a line at every tenth of the simulated time.
class ProgressLine {
 public:
  explicit ProgressLine(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0) {}
  void operator()(const FlowProgress& p) {
    if (quiet_) return;
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    if (elapsed < kProgressAfter) return;
    const double frac = p.end_time > 0 ? p.time / p.end_time : 1.0;
    if (tty_) {
      if (shown_ && std::chrono::duration<double>(now - last_).count() < 0.2 && frac < 1) return;
    } else {
      const int tenth = static_cast<int>(std::floor(frac * 10 + 1e-9));
      if (shown_ && tenth <= last_tenth_) return;
      last_tenth_ = tenth;
    }
    last_ = now;
    shown_ = true;
    const double left = frac > 0 ? elapsed * (1 - frac) / frac : 0;
    std::fprintf(stderr, "%ssimulate: t = %s of %s (%3.0f%%), %zu steps, %s elapsed, about %s left%s",
                 tty_ ? "\r" : "", days(p.time).c_str(), days(p.end_time).c_str(), 100 * frac, p.steps,
                 clock(elapsed).c_str(), clock(left).c_str(), tty_ ? "   " : "\n");
    std::fflush(stderr);
  }
  void finish() {
    if (shown_ && tty_) std::fputc('\n', stderr);
  }

 private:
  static constexpr double kProgressAfter = 2.0;  // s of wall time before the first line
  static std::string days(double s) {
    return s >= 86400 ? fmt::format("{:.1f} d", s / 86400) : fmt::format("{:.4g} s", s);
  }
  static std::string clock(double s) {
    const long t = std::lround(s);
    return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, t / 60 % 60, t % 60)
                     : fmt::format("{}:{:02}", t / 60, t % 60);
  }
  bool quiet_, tty_;
  bool shown_ = false;
  int last_tenth_ = -1;
  Clock::time_point start_ = Clock::now(), last_{};
};

// profile.svg: the numerical saturation at every node against the analytical profile.
void write_profile_svg(OutputDir& out, const Model& m, const TetMesh& tm, const FlowResult& fr,
                       const BuckleyLeverett& bl, double l1) {
  const size_t np = tm.points.size();
  const double W = 640, H = 400, L = 60, R = 20, T = 40, B = 50, xlen = m.box.max.x - m.box.min.x;
  auto X = [&](double x) { return L + (x - m.box.min.x) / xlen * (W - L - R); };
  auto Y = [&](double s) { return H - B - s * (H - T - B); };
  auto svg = fmt::output_file(out.file("profile.svg").string());
  svg.print(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
      "font-size=\"12\">\n",
      W, H);
  svg.print("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
  svg.print(
      "<text x=\"{}\" y=\"22\" text-anchor=\"middle\" font-size=\"14\">Sw at t = {:g} s against "
      "Buckley-Leverett "
      "(L1 error {:.3g} m)</text>\n",
      W / 2, fr.time, l1);
  svg.print(
      "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"black\"/><line x1=\"{}\" y1=\"{}\" x2=\"{}\" "
      "y2=\"{}\" stroke=\"black\"/>\n",
      L, H - B, W - R, H - B, L, T, L, H - B);
  for (int k = 0; k <= 5; ++k) {
    svg.print("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\">{:g}</text>\n",
              X(m.box.min.x + xlen * k / 5), H - B + 16, xlen * k / 5);
    svg.print("<text x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">{:g}</text>\n", L - 6, Y(k / 5.0) + 4,
              k / 5.0);
  }
  svg.print("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">x [m]</text>\n", (L + W - R) / 2, H - 12);
  const size_t stride = std::max<size_t>(1, np / 4000);
  for (size_t i = 0; i < np; i += stride)
    svg.print("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"1.2\" fill=\"#1f77b4\"/>\n", X(tm.points[i].x),
              Y(fr.sw[i]));
  std::string path;
  for (int k = 0; k <= 1000; ++k) {
    const double x = xlen * k / 1000;
    path += fmt::format("{}{:.1f},{:.1f}", k ? " L" : "M", X(m.box.min.x + x), Y(bl.saturation(x, fr.time)));
  }
  svg.print("<path d=\"{}\" fill=\"none\" stroke=\"#d62728\" stroke-width=\"2\"/>\n", path);
  svg.print(
      "<text x=\"{}\" y=\"{}\" fill=\"#d62728\">analytical (Welge)</text><text x=\"{}\" y=\"{}\" "
      "fill=\"#1f77b4\">CVFEM nodes</text>\n",
      W - 200, T + 14, W - 200, T + 30);
  svg.print("</svg>\n");
  svg.close();
}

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

void run_simulation(SimulationRun& run, const Model& m, const TetMesh& tm, nlohmann::ordered_json& timings,
                    const std::function<void(const FlowSnapshot&)>& snapshot) {
  const auto t0 = Clock::now();
  run.result = run_impes(tm, run.dual, run.problem, snapshot);
  const FlowResult& fr = run.result;
  timings["simulation_s"] = seconds_since(t0);
  timings["pressure_solves_s"] = fr.pressure_s;
  timings["transport_s"] = fr.transport_s;
  run.report = flow_json(fr, tm, run.well_nodes, run.counts);
  if (is_buckley_leverett(m)) buckley_leverett(m, tm, run.dual, run.problem, fr, run.report);
}

nlohmann::ordered_json simulate_stage(const Model& m, const TetMesh& tm,
                                      const std::vector<std::vector<Index>>& well_nodes, OutputDir& out,
                                      nlohmann::ordered_json& timings, std::vector<double>* final_sw,
                                      bool quiet) {
  SimulationRun run = prepare_simulation(m, tm, well_nodes, timings);
  ProgressLine progress(quiet);
  run.problem.progress = std::ref(progress);
  SnapshotWriter snapshots(out, tm, run.problem);
  run_simulation(run, m, tm, timings, std::ref(snapshots));
  progress.finish();
  const FlowResult& fr = run.result;
  snapshots.write_pvd();
  write_text_file(out.file("production.csv"), production_csv(fr));
  write_text_file(out.file("production.svg"), production_svg(fr));
  if (!quiet)
    for (const WellEvent& e : fr.well_events)
      std::fprintf(stderr, "simulate: t = %.6g d: well %s switched from %s to %s control: %s\n",
                   e.time / 86400, e.well.c_str(), to_string(e.from), to_string(e.to), e.why.c_str());
  // profile.csv: one row per node at the final time.
  {
    fmt::memory_buffer b;
    fmt::format_to(std::back_inserter(b), "x_m,y_m,z_m,cv_volume_m3,sw\n");
    for (size_t i = 0; i < tm.points.size(); ++i)
      fmt::format_to(std::back_inserter(b), "{},{},{},{},{}\n", tm.points[i].x, tm.points[i].y,
                     tm.points[i].z, run.dual.cv_volume[i], fr.sw[i]);
    write_text_file(out.file("profile.csv"), fmt::to_string(b));
  }
  if (is_buckley_leverett(m))
    write_profile_svg(out, m, tm, fr, buckley_leverett_case(m, run.problem),
                      run.report["l1_error_m"].get<double>());
  if (final_sw) *final_sw = fr.sw;
  return std::move(run.report);
}

}  // namespace sbrm::app
