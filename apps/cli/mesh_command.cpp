// sbrm mesh / simulate / run: read -> mesh -> measure -> (simulate) -> write, and sbrm quality.

#include <fmt/format.h>
#include <sys/resource.h>

#include <charconv>
#include <cmath>
#include <future>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "apps/cli/commands.hpp"
#include "apps/cli/failure.hpp"
#include "apps/report/json.hpp"
#include "apps/report/pictures.hpp"
#include "apps/report/run_page.hpp"
#include "apps/report/simulation_outputs.hpp"
#include "apps/stages/meshers.hpp"
#include "apps/stages/pipeline.hpp"
#include "core/io/output_dir.hpp"
#include "core/io/tet_mesh_readers.hpp"
#include "core/io/tet_mesh_writers.hpp"
#include "core/quality.hpp"
#include "meshing/plc_writers.hpp"
#include "solver/cvfem.hpp"

namespace sbrm::app {

const char* to_string(MeshCommand c) {
  switch (c) {
    case MeshCommand::Simulate:
      return "simulate";
    case MeshCommand::Run:
      return "run";
    case MeshCommand::Mesh:
      break;
  }
  return "mesh";
}

namespace {

void write_quality_files(const std::filesystem::path& csv_path, const std::filesystem::path& svg_path,
                         const TetMesh& mesh, const MeshQuality& q, const MeshQuality* before,
                         const std::string& title) {
  // std::to_chars: the text of printf's %.10g and %.6g (the columns' precision), at a fraction of
  // fmt's cost per number (a million-tet mesh has seven million of them).
  std::string csv = "tet,region,volume_m3,aspect_ratio,radius_edge,min_dihedral_deg,max_dihedral_deg\n";
  csv.reserve(csv.size() + 72 * q.tets.size());
  auto put = [&](auto v, int precision, char sep) {
    char b[64];
    std::to_chars_result r;
    if constexpr (std::is_floating_point_v<decltype(v)>)
      r = std::to_chars(b, b + sizeof b, v, std::chars_format::general, precision);
    else
      r = std::to_chars(b, b + sizeof b, v);
    csv.append(b, r.ptr);
    csv.push_back(sep);
  };
  for (size_t t = 0; t < q.tets.size(); ++t) {
    const TetQuality& tq = q.tets[t];
    put(t, 0, ',');
    put(mesh.tet_region[t], 0, ',');
    put(tq.volume, 10, ',');
    put(tq.aspect_ratio, 6, ',');
    put(tq.radius_edge, 6, ',');
    put(tq.min_dihedral_deg(), 6, ',');
    put(tq.max_dihedral_deg(), 6, '\n');
  }
  write_text_file(csv_path, csv);
  std::vector<HistogramSeries> aspect{{before ? "improved (written)" : "tets", q.aspect_hist}},
      dihedral{{before ? "improved (written)" : "dihedral angles", q.dihedral_hist}};
  if (before) {
    aspect.insert(aspect.begin(), {"mesher's mesh", before->aspect_hist});
    dihedral.insert(dihedral.begin(), {"mesher's mesh", before->dihedral_hist});
  }
  write_histogram_svg(svg_path,
                      {{fmt::format("{}: tet aspect ratio (TetGen's, paper figure 8)", title),
                        "aspect ratio (longest edge / smallest height)", aspect},
                       {fmt::format("{}: dihedral angles", title), "dihedral angle [degrees]", dihedral}});
}

std::string wells_csv(const Model& m, const MeshStage& ms) {
  std::string wcsv = "well,name,type,node,mesh_node,x_m,y_m,z_m,surface\n";
  for (size_t w = 0; w < ms.wells.nodes.size(); ++w)
    for (size_t k = 0; k < ms.wells.nodes[w].size(); ++k) {
      const WellNode& n = ms.wells.nodes[w][k];
      wcsv += fmt::format("{},{},{},{},{},{:.10g},{:.10g},{:.10g},{}\n", w, m.wells[w].name,
                          m.wells[w].kind == WellKind::Injector ? "injector" : "producer", k,
                          ms.run.well_nodes[w][k], n.position.x, n.position.y, n.position.z,
                          n.surface >= 0 ? ms.plc.surfaces[n.surface].name : "");
    }
  return wcsv;
}

}  // namespace

std::vector<std::string> MeshFormats::files() const {
  std::vector<std::string> f;
  if (vtu) f.push_back("mesh.vtu");
  if (msh) f.push_back("mesh.msh");
  if (tetgen) f.insert(f.end(), {"mesh.node", "mesh.ele", "mesh.face"});
  return f;
}

MeshFormats parse_mesh_formats(std::string_view list) {
  MeshFormats f;
  f.vtu = f.msh = f.tetgen = false;
  auto fail = [&](const std::string& why) {
    throw InvalidInput({{{"--formats", 0, 0},
                         "--formats",
                         fmt::format("'{}': {}; expected a comma-separated list of vtu, vtu-ascii, msh, "
                                     "msh-ascii, tetgen (default {})",
                                     list, why, kDefaultMeshFormats)}});
  };
  size_t n = 0;
  for (size_t pos = 0; pos <= list.size();) {
    const size_t end = std::min(list.find(',', pos), list.size());
    const std::string_view name = list.substr(pos, end - pos);
    pos = end + 1;
    ++n;
    auto take = [&](bool& on) {
      if (on) fail(fmt::format("'{}' repeats a file", name));
      on = true;
    };
    if (name == "vtu" || name == "vtu-ascii") {
      take(f.vtu);
      f.vtu_encoding = name == "vtu" ? VtuEncoding::Appended : VtuEncoding::Ascii;
    } else if (name == "msh" || name == "msh-ascii") {
      take(f.msh);
      f.msh_encoding = name == "msh" ? MshEncoding::Binary : MshEncoding::Ascii;
    } else if (name == "tetgen") {
      take(f.tetgen);
    } else {
      fail(name.empty() ? std::string("an empty name") : fmt::format("unknown format '{}'", name));
    }
  }
  if (n == 0) fail("no format");
  return f;
}

namespace {

// The mesh files need only the mesh: they are written while the mesh is measured. The names are
// registered first, in their order; wait() rethrows a writer's error.
class MeshWriters {
 public:
  MeshWriters(OutputDir& out, const Model& m, const SurfaceStages& st, const MeshStage& ms,
              const MeshFormats& formats) {
    const TetMesh& tm = ms.run.mesh;
    std::filesystem::path f_vtu, f_msh, base;
    if (formats.vtu) f_vtu = out.file("mesh.vtu");
    if (formats.msh) f_msh = out.file("mesh.msh");
    if (formats.tetgen) {
      base = out.file("mesh");
      out.file("mesh.node");
      out.file("mesh.ele");
      out.file("mesh.face");
    }
    quality_csv_ = out.file("quality.csv");
    quality_svg_ = out.file("quality.svg");
    const auto f_wells = out.file("wells.csv"), f_surface = out.file("surface.vtu"),
               f_poly = out.file("model.poly");
    props_ = region_properties(m);
    if (formats.vtu)
      jobs_.push_back(std::async(std::launch::async, [&, f_vtu, e = formats.vtu_encoding] {
        write_mesh_vtu(f_vtu, tm, props_, e);
      }));
    if (formats.msh)
      jobs_.push_back(std::async(std::launch::async,
                                 [&, f_msh, e = formats.msh_encoding] { write_msh41(f_msh, tm, e); }));
    if (formats.tetgen)
      jobs_.push_back(std::async(std::launch::async, [&, base] { write_tetgen_files(base, tm); }));
    jobs_.push_back(std::async(std::launch::async, [&, f_wells, f_surface, f_poly] {
      write_text_file(f_wells, wells_csv(m, ms));
      write_surface_vtu(f_surface, st.surface, st.plc);
      write_poly(f_poly, ms.plc);
    }));
  }
  // The destructor of a std::async future waits: an exception that leaves the command waits for
  // the writers before what they read is freed.
  /// `before`: the mesher's own mesh's quality when the improvement stage ran (overlaid in the SVG).
  void add_quality(const TetMesh& tm, const MeshQuality& q, const MeshQuality* before,
                   const std::string& title) {
    jobs_.push_back(std::async(std::launch::async, [&, before, title] {
      write_quality_files(quality_csv_, quality_svg_, tm, q, before, title);
    }));
  }
  void wait() {
    for (auto& j : jobs_) j.get();
  }

 private:
  RegionProperties props_;
  std::filesystem::path quality_csv_, quality_svg_;
  std::vector<std::future<void>> jobs_;
};

// The mesher's own mesh, measured as the written one is, when the improvement stage ran.
// Runs while the improvement stage changes ms.run.mesh: reads only the mesher's mesh and the
// run's other fields.
Assessment assess_mesher_mesh(const MeshStage& ms, const Model& m) {
  MesherRun before;
  before.mesh = *ms.mesher_mesh;
  before.mesher = ms.run.mesher;
  before.facet_distance = ms.run.facet_distance;
  return assess(before, ms.plc, m, {.wrong_sign_edges = true});
}

nlohmann::ordered_json improvement_json(const Model& m, const MeshStage& ms, const Assessment& before,
                                        const Assessment& after) {
  const ImproveStats& s = ms.improve;
  const ImproveOptions& o = m.mesh.improve;
  nlohmann::ordered_json j;
  j["options"] = {{"max_passes", o.max_passes},
                  {"aspect_work", o.aspect_work},
                  {"flips", o.flips},
                  {"smoothing", o.smoothing},
                  {"facet_smoothing", o.facet_smoothing}};
  j["passes"] = s.passes;
  j["face_flips_2_3"] = s.flips23;
  j["edge_removals"] = s.edge_removals;
  j["interior_vertices_moved"] = s.smoothed;
  j["facet_vertices_moved"] = s.facet_smoothed;
  j["points"] = {{"fixed", s.fixed_points}, {"facet", s.facet_points}, {"free", s.free_points}};
  j["tets_before"] = s.tets_before;
  j["tets_after"] = s.tets_after;
  j["seconds"] = s.seconds;
  j["kept"] =
      "checked: every tet positive (exact orientation), PLC vertices and well nodes bit for bit, "
      "surface faces and markers, region volumes to 1e-12 of the mesher's";
  j["before"] = {{"quality", quality_json(before.quality)},
                 {"slivers_below_5_deg", before.slivers},
                 {"dual", dual_json(*before.dual)}};
  j["after"] = {{"quality", quality_json(after.quality)},
                {"slivers_below_5_deg", after.slivers},
                {"dual", dual_json(*after.dual)}};
  return j;
}

nlohmann::ordered_json mesh_report(const std::string& path, MeshCommand command, const Model& m,
                                   const SurfaceStages& st, const MeshStage& ms, const Assessment& a,
                                   const Assessment* before, nlohmann::ordered_json sim,
                                   const nlohmann::ordered_json& timings, const MeshFormats& formats) {
  nlohmann::ordered_json r;
  r["sbrm_version"] = SBRM_VERSION;
  r["command"] = to_string(command);
  r["model"] = {{"file", path}, {"name", m.name}};
  r["ok"] = true;
  r["intersections"] = intersections_json(m);
  r["plc"] = plc_json(st);
  r["geometry"] = geometry_json(st);
  r["mesh"] = mesh_json(ms.run, a, m, ms.wells);
  if (!a.fidelity.empty()) r["surface_fidelity"] = fidelity_json(a.fidelity, ms.run.facet_distance);
  r["quality"] = quality_json(a.quality);
  r["mesh_dual"] = dual_json(*a.dual);
  r["improvement"] =
      before ? improvement_json(m, ms, *before, a) : nlohmann::ordered_json{{"enabled", false}};
  if (before) r["improvement"]["enabled"] = true;
  if (!sim.is_null()) {
    r["dual"] = sim["dual"];
    sim.erase("dual");
    r["simulation"] = sim;
  }
  r["conformity"] = conformity_json(a, true);
  r["exactness"] = exactness_json(a);
  r["timings"] = timings;
  std::vector<std::string> files = formats.files();
  files.insert(files.end(), {"quality.csv", "quality.svg", "wells.csv", "surface.vtu", "model.poly",
                             "surfaces.svg", "section.svg"});
  if (r.contains("simulation"))
    files.insert(files.end(), {"saturation.svg", "production.csv", "production.svg"});
  files.insert(files.end(), {"index.html", "report.json"});
  r["files"] = files;
  return r;
}

void print_dual_line(const char* label, const DualFigures& d) {
  std::cout << fmt::format(
      "  {:<9} {} of {} edges wrong-sign ({:.1f}%, isotropic K); smallest control volume {:.3g} m^3 = "
      "1/{:.0f} of "
      "the median, at ({:.6g}, {:.6g}, {:.6g})\n",
      label, d.wrong_sign.total, d.wrong_sign.edges,
      100.0 * static_cast<double>(d.wrong_sign.total) /
          static_cast<double>(std::max<size_t>(d.wrong_sign.edges, 1)),
      d.cv_min, d.cv_min > 0 ? d.cv_median / d.cv_min : 0.0, d.cv_min_at.x, d.cv_min_at.y, d.cv_min_at.z);
}

void print_mesh_summary(const std::string& path, const std::string& out_dir, MeshCommand command,
                        const Model& m, const SurfaceStages& st, const MeshStage& ms, const Assessment& a,
                        const Assessment* before, const nlohmann::ordered_json& report, double mesh_stages_s,
                        const MeshFormats& formats) {
  const MesherRun& run = ms.run;
  const TetMesh& tm = run.mesh;
  const MeshQuality& q = a.quality;
  const nlohmann::ordered_json& timings = report["timings"];
  if (report.contains("simulation")) {
    const auto& sim = report["simulation"];
    std::cout << fmt::format(
        "  simulate  {} steps to t = {:g} s, {} pressure solves; mass balance {:.1e}; Sw in [{:.6g}, "
        "{:.6g}]; "
        "{} wrong-sign edges of {}\n",
        sim["steps"].get<size_t>(), sim["time_s"].get<double>(), sim["pressure_solves"].get<size_t>(),
        sim["mass_balance_rel"].get<double>(), sim["sw_min"].get<double>(), sim["sw_max"].get<double>(),
        report["dual"]["wrong_sign_edges"].get<size_t>(), report["dual"]["edges"].get<size_t>());
    if (sim.contains("production") && sim["production"].contains("field_cum_oil_sm3")) {
      const auto& pr = sim["production"];
      const auto& bt = pr["water_breakthrough_time_days"];
      std::cout << fmt::format(
          "  produced  oil {:.6g} sm3, water {:.6g} sm3, injected {:.6g} sm3; water cut {:.3f} at the end; "
          "water breakthrough {}; {} well control switches\n",
          pr["field_cum_oil_sm3"].get<double>(), pr["field_cum_water_sm3"].get<double>(),
          pr["field_cum_water_injected_sm3"].get<double>(), pr["field_water_cut"].get<double>(),
          bt.is_null() ? std::string("none") : fmt::format("at {:.4g} days", bt.get<double>()),
          sim["well_events"].size());
    }
    if (sim.contains("l1_error_m"))
      std::cout << fmt::format("  Buckley-Leverett L1 error {:.4g} m (front at {:.4g} m)\n",
                               sim["l1_error_m"].get<double>(),
                               sim["buckley_leverett"]["front_position_m"].get<double>());
  }
  // TetGen keeps the PLC exactly: its region volumes match the exact PLC volumes to ~1e-14 and its
  // faces cover every facet. When they do not, the mesh is wrong somewhere (seen: tets in the
  // wrong region where two surfaces lie micrometres apart) and the user must hear it.
  const bool conformity_ok = a.conformity.ok(a.tolerance.area_rel);
  if (a.exact_mesher && !a.exactness.ok())
    std::cerr << fmt::format(
        "warning: {}: the TetGen mesh does not reproduce the model exactly (worst region volume "
        "error {:.2e}, conformity {}): tets may carry the wrong region where surfaces nearly "
        "touch; mesh.tetgen.keep_surface: true (TetGen -Y) keeps the surfaces as they are; "
        "see report.json mesh.regions and conformity\n",
        path, a.exactness.worst_volume_rel_error, conformity_ok ? "ok" : "failed");
  std::cout << "sbrm " << to_string(command) << " " << path << " -> " << out_dir << "\n";
  print_model_line(m);
  print_plc_lines(st);
  std::cout << fmt::format(
      "  wells     {} wells, {} nodes inside the model, {} surface crossings inserted (spacing {:g} m)\n",
      m.wells.size(), ms.wells.extra_points.size(), ms.wells.crossings, m.well_spacing());
  std::cout << fmt::format("  {:<9} {}: {} nodes, {} tets in {:.2f} s (peak {:.0f} MiB)\n", label(run.mesher),
                           run.options, tm.points.size(), tm.tets.size(), run.seconds, run.peak_rss_mb);
  if (before) {
    const ImproveStats& is = ms.improve;
    const MeshQuality& b = before->quality;
    std::cout << fmt::format(
        "  before    aspect ratio max {:.3g}, {:.2f}% above 6; dihedral {:.2f}..{:.2f} deg; {} below 5 deg "
        "(the "
        "mesher's mesh)\n",
        b.aspect_max, 100 * b.fraction_aspect_above_6, b.dihedral_min, b.dihedral_max, before->slivers);
    print_dual_line("", *before->dual);
    std::cout << fmt::format(
        "  improve   {} passes in {:.2f} s: {} face flips, {} edge removals, {} interior and {} facet "
        "vertices "
        "moved; {} -> {} tets; kept exactly (checked)\n",
        is.passes, is.seconds, is.flips23, is.edge_removals, is.smoothed, is.facet_smoothed, is.tets_before,
        is.tets_after);
  }
  if (!a.fidelity.empty())
    std::cout << fmt::format(
        "  fidelity  worst symmetric Hausdorff distance {:.3g} m (facet_distance {:.3g} m)\n",
        a.max_hausdorff(), run.facet_distance);
  std::cout << fmt::format(
      "  quality   aspect ratio max {:.3g}, {:.2f}% above 6; dihedral {:.2f}..{:.2f} deg (bound {:.3f}); {} "
      "below "
      "5 deg; radius-edge max {:.3g}\n",
      q.aspect_max, 100 * q.fraction_aspect_above_6, q.dihedral_min, q.dihedral_max, st.geometry.bound_deg(),
      a.slivers, q.radius_edge_max);
  if (a.dual) print_dual_line("CVFEM", *a.dual);
  std::cout << fmt::format(
      "  volumes   worst region volume error {:.2e} relative to the exact PLC volumes; conformity {}\n",
      a.exactness.worst_volume_rel_error, conformity_ok ? "ok" : "FAILED");
  const std::string mesher = to_string(run.mesher);
  std::cout << fmt::format(
      "  time      {:.2f} s in all; meshing {:.2f} s, of which {:.2f} s outside {} ({:.0f}% of its time){}\n",
      timings["total_s"].get<double>(), mesh_stages_s, timings["outside_" + mesher + "_s"].get<double>(),
      label(run.mesher), 100 * timings["outside_over_" + mesher].get<double>(),
      before ? fmt::format(" and the improvement's {:.2f} s",
                           timings.value("improve_s", 0.0) + timings.value("improve_check_s", 0.0))
             : "");
  std::string files;
  for (const std::string& f : formats.files()) files += f + ", ";
  std::cout << fmt::format("  wrote     {}/{}quality.csv/.svg, wells.csv, report.json\n", out_dir, files);
}

// sbrm simulate, and sbrm run on a model with a simulated time: the flow on the mesh.
bool simulates(MeshCommand command, const Model& m) {
  return command == MeshCommand::Simulate || (command == MeshCommand::Run && m.simulation.end_time_s > 0);
}

nlohmann::ordered_json simulate(const Model& m, const MeshStage& ms, OutputDir& out,
                                nlohmann::ordered_json& timings, std::vector<double>& final_sw, bool quiet) {
  return simulate_stage(m, ms.run.mesh, ms.run.well_nodes, out, timings, &final_sw, quiet);
}

// The pictures of a meshed (and simulated) model, written into `out` and returned for the page.
std::vector<PagePicture> mesh_pictures(OutputDir& out, const Model& m, const SurfaceStages& st,
                                       const MeshStage& ms, const Assessment& a, const SectionPlane& section,
                                       const std::vector<double>& final_sw, double time_s) {
  const std::string title = m.name.empty() ? "model" : m.name;
  std::vector<PagePicture> pics;
  pics.push_back({"the model's surfaces, coloured by surface (paper figure 6); the section's outline dashed",
                  "surfaces.svg", surfaces_svg(m, st.plc, section)});
  const MeshSection cut = cut_mesh(ms.run.mesh, section, m.box);
  pics.push_back(
      {"a vertical section through the mesh, coloured by region, the worst tets marked (figures 7, 10)",
       "section.svg",
       section_svg(ms.run.mesh, cut, a.quality, fmt::format("{} ({})", title, label(ms.run.mesher)))});
  if (!final_sw.empty())
    pics.push_back({"the water saturation on that section at the last report time (figure 11)",
                    "saturation.svg", saturation_svg(ms.run.mesh, cut, final_sw, time_s, title)});
  for (const auto& p : pics) write_text_file(out.file(p.file), p.svg);
  pics.push_back(
      {"aspect ratio and dihedral angle histograms", "quality.svg", read_svg(out.file("quality.svg"))});
  if (std::filesystem::exists(out.file("profile.svg")))
    pics.push_back(
        {"the saturation against Buckley-Leverett", "profile.svg", read_svg(out.file("profile.svg"))});
  if (!final_sw.empty() && std::filesystem::exists(out.file("production.svg")))
    pics.push_back({"the producers' water cut and the field's rates against time", "production.svg",
                    read_svg(out.file("production.svg"))});
  return pics;
}

}  // namespace

int mesh(const std::string& path, const std::string& out_dir, Mesher mesher, MeshCommand command,
         const MeshFormats& formats, const std::string& section_text, bool quiet) {
  return run_command(to_string(command), path, out_dir, [&] {
    const auto t_start = Clock::now();
    nlohmann::ordered_json timings;
    if (mesher == Mesher::Cgal && !cgal_mesh3_built())
      throw InvalidInput(
          "--mesher cgal: this sbrm was built without CGAL Mesh_3 (configure with "
          "-DSBRM_WITH_CGAL_MESH3=ON)");
    auto t0 = Clock::now();
    const Model m = load_model(path, &timings);
    print_model_warnings(m);
    const SectionPlane section = parse_section(section_text, m);
    timings["parse_s"] = seconds_since(t0);
    const SurfaceStages st = surface_stages(m, timings);
    if (!st.check.ok()) return fail_plc_check(m, st, to_string(command), out_dir);
    // The mesher's own mesh is measured while the improvement stage runs (on the other core).
    std::optional<Assessment> before;
    const MeshStage ms =
        mesh_stage(m, st, mesher, timings, [&](const MeshStage& s) { before = assess_mesher_mesh(s, m); });

    const auto t_write = Clock::now();
    OutputDir out(out_dir);
    // `a` is declared before the writers that read it: when an exception (std::bad_alloc under a
    // memory limit) leaves this scope, the writers are joined before `a` is freed.
    Assessment a;
    MeshWriters writers(out, m, st, ms, formats);
    a = assess(ms.run, ms.plc, m, {.fidelity = mesher == Mesher::Cgal, .wrong_sign_edges = true}, &timings);
    writers.add_quality(ms.run.mesh, a.quality, before ? &before->quality : nullptr,
                        m.name.empty() ? "mesh" : m.name);
    writers.wait();
    timings["write_s"] = seconds_since(t_write);
    const double mesh_stages_s = seconds_since(t_start);  // everything up to here: the meshing path
    nlohmann::ordered_json sim;
    std::vector<double> final_sw;
    if (simulates(command, m)) sim = simulate(m, ms, out, timings, final_sw, quiet);
    const auto t_pictures = Clock::now();
    const std::vector<PagePicture> pictures = mesh_pictures(
        out, m, st, ms, a, section, final_sw, sim.is_null() ? 0.0 : sim["time_s"].get<double>());
    timings["pictures_s"] = seconds_since(t_pictures);
    timings["total_s"] = seconds_since(t_start);
    // A memory figure beside the times: the peak resident set of this process and of the mesher's
    // child (its own process, meshing/child_process.hpp), in MiB (getrusage's ru_maxrss).
    rusage self{};
    getrusage(RUSAGE_SELF, &self);
    timings["peak_rss_mb"] = static_cast<double>(self.ru_maxrss) / 1024.0;
    timings["mesher_peak_rss_mb"] = ms.run.peak_rss_mb;
    // Our own meshing stages (parse, sampling, PLC, checks, wells, quality, writers) beside the mesher's
    // call; the improvement stage (its operations and its check) is work on the mesh of its own,
    // counted apart (improve_s, improve_check_s).
    const std::string key = to_string(mesher);
    const double improvement = timings.value("improve_s", 0.0) + timings.value("improve_check_s", 0.0);
    const double outside = mesh_stages_s - ms.run.seconds - improvement;
    timings["outside_" + key + "_s"] = outside;
    timings["outside_over_" + key] = ms.run.seconds > 0 ? outside / ms.run.seconds : 0.0;

    const nlohmann::ordered_json report = mesh_report(
        path, command, m, st, ms, a, before ? &*before : nullptr, std::move(sim), timings, formats);
    const std::string summary = captured_stdout([&] {
      print_mesh_summary(path, out_dir, command, m, st, ms, a, before ? &*before : nullptr, report,
                         mesh_stages_s, formats);
      std::cout << fmt::format("  pictures  {}/surfaces.svg, section.svg{}; the page {}/index.html\n",
                               out_dir, final_sw.empty() ? "" : ", saturation.svg", out_dir);
    });
    // Every file written so far (a name staged as a stem, "mesh" of mesh.node/.ele/.face, is none).
    std::vector<std::string> files;
    for (const auto& n : out.names())
      if (std::filesystem::is_regular_file(out.file(n))) files.push_back(n);
    files.push_back("report.json");
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    write_text_file(out.file("index.html"), run_page(report, summary, pictures, files));
    write_text_file(out.file("report.json"), report.dump(2) + "\n");
    out.commit();
    std::cout << summary;
    return 0;
  });
}

int quality(const std::string& mesh_path, const std::string& out_dir, const std::string& model_path) {
  return run_command("quality", mesh_path, out_dir, [&] {
    const auto t0 = Clock::now();
    const TetMesh m = read_tet_mesh(mesh_path);
    check_invariants(m);
    const MeshQuality q = measure_quality(m);
    nlohmann::ordered_json r;
    r["sbrm_version"] = SBRM_VERSION;
    r["command"] = "quality";
    r["input"] = mesh_path;
    r["ok"] = true;
    nlohmann::ordered_json regions = nlohmann::ordered_json::array();
    for (const auto& rv : q.regions)
      regions.push_back({{"id", rv.id}, {"name", rv.name}, {"tets", rv.tets}, {"volume", rv.volume}});
    r["mesh"] = {
        {"nodes", m.points.size()}, {"tets", m.tets.size()}, {"faces", m.faces.size()}, {"regions", regions}};
    r["quality"] = quality_json(q);
    // CVFEM's mesh-quality figure: edges whose assembled coefficient has the wrong sign, here for
    // an isotropic unit permeability (a property of the mesh alone; sbrm simulate reports it for
    // the model's own K).
    const DualFigures dual = dual_figures(m);
    const WrongSignEdges& ws = dual.wrong_sign;
    r["dual"] = dual_json(dual);
    // The bound of the smallest dihedral angle: the smallest junction wedge of the model's PLC.
    std::optional<SurfaceStages> st;
    if (!model_path.empty()) {
      nlohmann::ordered_json unused;
      st = surface_stages(load_model(model_path), unused);
      r["geometry"] = geometry_json(*st);
      r["geometry"]["model"] = model_path;
    }
    r["timings"] = {{"total_s", seconds_since(t0)}};
    if (!out_dir.empty()) {
      OutputDir out(out_dir);
      write_quality_files(out.file("quality.csv"), out.file("quality.svg"), m, q, nullptr,
                          std::filesystem::path(mesh_path).filename().string());
      write_text_file(out.file("report.json"), r.dump(2) + "\n");
      out.commit();
    }
    std::cout << "sbrm quality " << mesh_path << "\n";
    std::cout << fmt::format("  mesh      {} nodes, {} tets, {} surface faces, {} regions\n", m.points.size(),
                             m.tets.size(), m.faces.size(), m.region_names.size());
    std::cout << fmt::format(
        "  quality   aspect ratio max {:.3g} (mean {:.3g}), {:.2f}% above 6; dihedral {:.2f}..{:.2f} deg; "
        "radius-edge max {:.3g}; smallest volume {:.3g} m^3\n",
        q.aspect_max, q.aspect_mean, 100 * q.fraction_aspect_above_6, q.dihedral_min, q.dihedral_max,
        q.radius_edge_max, q.volume_min);
    if (st && !st->geometry.junctions.empty()) {
      const JunctionWedge& w = st->geometry.junctions.front();
      std::cout << fmt::format(
          "  bound     smallest dihedral {:.3f} deg against the bound {:.3f} deg of {} (its smallest "
          "junction "
          "wedge, '{}'|'{}' along {})\n",
          q.dihedral_min, w.angle_deg, model_path, st->plc.surface_name(w.surface_a),
          st->plc.surface_name(w.surface_b), w.curve);
    }
    for (const auto& rv : q.regions)
      std::cout << fmt::format("  region    {}: {} tets, {:.9g} m^3\n", rv.name, rv.tets, rv.volume);
    std::cout << fmt::format(
        "  CVFEM     {} of {} edges have a wrong-sign coefficient (isotropic K: no M-matrix there)\n",
        ws.total, ws.edges);
    return 0;
  });
}

}  // namespace sbrm::app
