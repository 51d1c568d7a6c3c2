// The outputs of the simulation stage (sbrm simulate / run): solution.pvd and a VTU per snapshot,
// production.csv/.svg, profile.csv and, for a Buckley-Leverett case, profile.svg; the progress line.

#include "apps/report/simulation_outputs.hpp"

#include <fmt/format.h>
#include <fmt/os.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>

#include "apps/report/pictures.hpp"
#include "core/io/text_file.hpp"
#include "core/io/vtu_writer.hpp"
#include "core/units.hpp"
#include "solver/buckley_leverett.hpp"
#include "solver/impes.hpp"

namespace sbrm::app {

namespace {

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
    TextFile pvd(out_.file("solution.pvd"));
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
    // The time left at the pace so far: "unknown" until the run has gone 0.1% of its way.
    const double left = frac >= 1e-3 ? elapsed * (1 - frac) / frac : -1;
    const std::string left_text =
        left >= 0 && left < 1e8 ? "about " + clock(left) + " left" : std::string("time left unknown");
    std::fprintf(stderr, "%ssimulate: t = %s of %s (%3.0f%%), %zu steps, %s elapsed, %s%s", tty_ ? "\r" : "",
                 days(p.time).c_str(), days(p.end_time).c_str(), 100 * frac, p.steps, clock(elapsed).c_str(),
                 left_text.c_str(), tty_ ? "   " : "\n");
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
  TextFile svg(out.file("profile.svg"));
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

}  // namespace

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
