// sbrm compare: TetGen and CGAL Mesh_3 on the same PLC at matched sizes, measured by the same code.

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli/commands.hpp"
#include "apps/cli/failure.hpp"
#include "apps/report/json.hpp"
#include "apps/report/pictures.hpp"
#include "apps/report/run_page.hpp"
#include "apps/stages/meshers.hpp"
#include "apps/stages/pipeline.hpp"
#include "core/io/output_dir.hpp"
#include "core/io/tet_mesh_writers.hpp"
#include "meshing/conformity.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"
#ifdef SBRM_WITH_CGAL_MESH3
#include "meshing/cgal_mesh3_backend.hpp"
#endif

namespace sbrm::app {

#ifdef SBRM_WITH_CGAL_MESH3
namespace {

// Counts within this factor of each other are "comparable" (the issue: within 20%).
constexpr double kMatch = 0.2;
constexpr int kMaxAttempts = 6;

struct Measured {
  MesherRun run;
  Assessment a;
  nlohmann::ordered_json json;
};

Measured measure(MesherRun run, const Plc& plc, const Model& m, const PlacedWells& none) {
  Measured x;
  x.run = std::move(run);
  check_invariants(x.run.mesh);
  // Both by the same code, each with its own conformity tolerance (CGAL: its facet distance).
  x.a = assess(x.run, plc, m, {.fidelity = true, .wrong_sign_edges = true});
  x.json["mesh"] = mesh_json(x.run, x.a, m, none);
  x.json["quality"] = quality_json(x.a.quality);
  x.json["surface_fidelity"] = fidelity_json(x.a.fidelity, x.run.facet_distance);
  x.json["conformity"] = conformity_json(x.a, false);
  x.json["exactness"] = exactness_json(x.a);
  x.json["dual"] = dual_json(*x.a.dual);
  return x;
}

// CGAL at the model's criteria, then its sizes scaled by (count ratio)^(1/3) until its tet count
// is within kMatch of TetGen's; every attempt goes into `attempts`.
MesherRun cgal_at_matched_count(const Model& m, const Plc& plc, size_t tetgen_tets,
                                nlohmann::ordered_json& attempts) {
  const PlacedWells none;
  CgalMeshOptions o = m.mesh.cgal;
  const CgalCriteria base = cgal_criteria(o, m.edge_length());
  o.edge_size = base.edge_size;
  o.facet_size = base.facet_size;
  o.cell_size = base.cell_size;
  o.facet_distance = base.facet_distance;
  MesherRun cg;
  for (int k = 0;; ++k) {
    cg = run_cgal(m, plc, none, &o);
    const double ratio = static_cast<double>(cg.mesh.tets.size()) / static_cast<double>(tetgen_tets);
    attempts.push_back({{"facet_size_m", o.facet_size},
                        {"cell_size_m", o.cell_size},
                        {"edge_size_m", o.edge_size},
                        {"tets", cg.mesh.tets.size()},
                        {"ratio_to_tetgen", ratio},
                        {"seconds", cg.seconds}});
    std::cerr << fmt::format("sbrm compare: CGAL run {}: {} tets ({:.2f} x TetGen's {})\n", k + 1,
                             cg.mesh.tets.size(), ratio, tetgen_tets);
    if (std::abs(ratio - 1) <= kMatch) break;
    if (k + 1 == kMaxAttempts)
      throw MeshingFailed(
          fmt::format("CGAL's tet count did not come within {:.0f}% of TetGen's ({}) in {} runs "
                      "(last: {}); set mesh.cgal sizes by hand",
                      100 * kMatch, tetgen_tets, kMaxAttempts, cg.mesh.tets.size()));
    const double f = std::clamp(std::cbrt(ratio), 0.5, 2.0);
    o.facet_size *= f;
    o.cell_size *= f;
    o.edge_size *= f;
  }
  return cg;
}

struct Column {
  const char* label;  // TetGen, TetGen + improvement, CGAL Mesh_3
  const Measured* x;
};

std::string markdown(const Model& m, const std::string& path, const std::vector<Column>& cols,
                     const Measured& c, const ImproveStats& improve, const nlohmann::ordered_json& attempts,
                     const Plc& plc, const PlcGeometry& geometry) {
  const Measured& t = *cols.front().x;
  std::string s = fmt::format(
      "# sbrm compare: {}\n\nModel `{}`; the meshers on the same PLC (wells left out), "
      "measured by the same code (core/quality, meshing/surface_fidelity, meshing/conformity, "
      "solver/cvfem).\n\n",
      m.name, path);
  s += fmt::format(
      "- TetGen: `{}`\n- TetGen + improvement: the TetGen mesh after the improvement stage (mesh.improve; "
      "{} passes, {} face flips, {} edge removals, {} + {} vertices moved, {:.2f} s)\n- CGAL: {}\n- size "
      "matching: {} CGAL run(s) against TetGen's count; tet counts within {:.0f}% when the last ratio lies "
      "in "
      "[{:.2f}, {:.2f}]\n\n",
      t.run.options, improve.passes, improve.flips23, improve.edge_removals, improve.smoothed,
      improve.facet_smoothed, improve.seconds, c.run.options, attempts.size(), 100 * kMatch, 1 - kMatch,
      1 + kMatch);
  if (!geometry.junctions.empty()) {
    const JunctionWedge& w = geometry.junctions.front();
    s += fmt::format(
        "The bound of the smallest dihedral angle: {:.3f} deg, the smallest junction wedge of the PLC "
        "('{}'|'{}' along {}, compare.json `geometry`); no mesh that keeps the PLC's facets has a larger "
        "smallest dihedral (CGAL Mesh_3 approximates the curved surfaces, so for it the bound holds only "
        "approximately).\n\n",
        w.angle_deg, plc.surface_name(w.surface_a), plc.surface_name(w.surface_b), w.curve);
  }
  s += "|";
  for (const Column& col : cols) s += fmt::format(" | {}", col.label);
  s += " |\n|---";
  for (size_t k = 0; k < cols.size(); ++k) s += "|---:";
  s += "|\n";
  auto row = [&](const std::string& name, auto&& cell) {
    s += "| " + name;
    for (const Column& col : cols) s += " | " + cell(*col.x);
    s += " |\n";
  };
  row("nodes", [](const Measured& x) { return fmt::format("{}", x.run.mesh.points.size()); });
  row("tets", [](const Measured& x) { return fmt::format("{}", x.run.mesh.tets.size()); });
  row("wall time [s]", [](const Measured& x) { return fmt::format("{:.2f}", x.run.seconds); });
  row("peak memory [MiB]", [](const Measured& x) { return fmt::format("{:.0f}", x.run.peak_rss_mb); });
  row("aspect ratio max / mean", [](const Measured& x) {
    return fmt::format("{:.3g} / {:.3g}", x.a.quality.aspect_max, x.a.quality.aspect_mean);
  });
  row("tets with aspect ratio > 6",
      [](const Measured& x) { return fmt::format("{:.2f}%", 100 * x.a.quality.fraction_aspect_above_6); });
  row("dihedral min / max [deg]", [](const Measured& x) {
    return fmt::format("{:.2f} / {:.2f}", x.a.quality.dihedral_min, x.a.quality.dihedral_max);
  });
  row("slivers (dihedral < 5 deg)", [](const Measured& x) { return fmt::format("{}", x.a.slivers); });
  row("radius-edge max",
      [](const Measured& x) { return fmt::format("{:.3g}", x.a.quality.radius_edge_max); });
  row("worst region volume error",
      [](const Measured& x) { return fmt::format("{:.2e}", x.a.exactness.worst_volume_rel_error); });
  row("max Hausdorff distance to the surfaces [m]",
      [](const Measured& x) { return fmt::format("{:.3g}", x.a.max_hausdorff()); });
  row("boundary conformity", [](const Measured& x) {
    const bool ok = x.a.conformity.ok(x.a.tolerance.area_rel);
    if (x.a.exact_mesher) return std::string(ok ? "ok" : "failed");
    return fmt::format("{} (within {:.3g} m, area {:.1f}%)", ok ? "ok" : "failed", x.a.tolerance.distance_m,
                       100 * x.a.tolerance.area_rel);
  });
  row("CVFEM wrong-sign edges (isotropic K)", [](const Measured& x) {
    const WrongSignEdges& w = x.a.dual->wrong_sign;
    return fmt::format(
        "{} of {} ({:.1f}%)", w.total, w.edges,
        100.0 * static_cast<double>(w.total) / static_cast<double>(std::max<size_t>(w.edges, 1)));
  });
  row("smallest control volume / median", [](const Measured& x) {
    return fmt::format("1/{:.0f}", x.a.dual->cv_min > 0 ? x.a.dual->cv_median / x.a.dual->cv_min : 0.0);
  });
  s += "\n## Region volumes [m^3]\n\n| region | exact (PLC)";
  for (const Column& col : cols) s += fmt::format(" | {}", col.label);
  s += " |\n|---|---:";
  for (size_t k = 0; k < cols.size(); ++k) s += "|---:";
  s += "|\n";
  for (size_t r = 0; r < t.a.quality.regions.size(); ++r) {
    s += fmt::format("| {} | {:.9g}", t.a.quality.regions[r].name, t.a.exact_volume[r]);
    for (const Column& col : cols)
      s += r < col.x->a.quality.regions.size() ? fmt::format(" | {:.9g}", col.x->a.quality.regions[r].volume)
                                               : std::string(" | ");
    s += " |\n";
  }
  s += fmt::format(
      "\n## Surface fidelity: symmetric Hausdorff distance [m] (CGAL facet distance {:.3g} m)\n\n"
      "| surface | TetGen | CGAL | CGAL's worst point |\n|---|---:|---:|---|\n",
      c.run.facet_distance);
  for (size_t k = 0; k < t.a.fidelity.size() && k < c.a.fidelity.size(); ++k)
    s += fmt::format("| {} | {:.3g} | {:.3g} | ({:.0f}, {:.0f}, {:.0f}) |\n", t.a.fidelity[k].name,
                     t.a.fidelity[k].symmetric, c.a.fidelity[k].symmetric, c.a.fidelity[k].where.x,
                     c.a.fidelity[k].where.y, c.a.fidelity[k].where.z);
  s += "\nHistograms: compare.svg (aspect ratio, dihedral angles, radius-edge ratio; fractions of each "
       "mesh's tets).\n";
  return s;
}

// The TetGen mesh after the improvement stage (the model's mesh.improve options, on even when the
// model turns the stage off: the column shows what it does), checked as every run checks it.
std::pair<MesherRun, ImproveStats> improved(const MesherRun& tetgen, const Plc& plc, const Model& m) {
  MesherRun r = tetgen;
  ImproveOptions o = m.mesh.improve;
  o.enabled = true;
  const ImproveStats s = improve_mesh(r.mesh, std::vector<char>(plc.points.size(), 1), o);
  const std::vector<std::string> broken = improvement_kept(tetgen.mesh, r.mesh, plc.points.size());
  if (!broken.empty())
    throw MeshingFailed(
        "the mesh improvement stage broke the mesh (a bug in sbrm: please report the model): " +
            broken.front(),
        FailureKind::BadMesh);
  r.seconds = s.seconds;
  r.options = "improvement stage";
  return {std::move(r), s};
}

}  // namespace

int compare(const std::string& path, const std::string& out_dir, const std::string& section_text) {
  return run_command("compare", path, out_dir, [&] {
    const auto t_start = Clock::now();
    Model m = load_model(path);
    print_model_warnings(m);
    const SectionPlane section = parse_section(section_text, m);  // before the wells are dropped
    nlohmann::ordered_json timings;
    SurfaceStages st = surface_stages(m, timings);
    if (!st.check.ok()) return fail_plc_check(m, st, "compare", out_dir);
    m.wells.clear();  // the same PLC for both meshers: Mesh_3 takes no interior well points
    const PlacedWells none;
    Measured tet = measure(run_tetgen(m, st.plc, none), st.plc, m, none);
    auto [improved_run, improve] = improved(tet.run, st.plc, m);
    Measured imp = measure(std::move(improved_run), st.plc, m, none);
    nlohmann::ordered_json attempts = nlohmann::ordered_json::array();
    Measured cgx =
        measure(cgal_at_matched_count(m, st.plc, tet.run.mesh.tets.size(), attempts), st.plc, m, none);

    OutputDir out(out_dir);
    nlohmann::ordered_json j;
    j["sbrm_version"] = SBRM_VERSION;
    j["command"] = "compare";
    j["model"] = {{"file", path}, {"name", m.name}};
    j["plc"] = plc_json(st);
    j["geometry"] = geometry_json(st);
    j["size_matching"] = {{"target", fmt::format("CGAL tets within {:.0f}% of TetGen's", 100 * kMatch)},
                          {"attempts", attempts}};
    j["tetgen"] = tet.json;
    j["tetgen_improved"] = imp.json;
    j["tetgen_improved"]["improvement"] = {{"passes", improve.passes},
                                           {"face_flips_2_3", improve.flips23},
                                           {"edge_removals", improve.edge_removals},
                                           {"interior_vertices_moved", improve.smoothed},
                                           {"facet_vertices_moved", improve.facet_smoothed},
                                           {"seconds", improve.seconds}};
    j["cgal"] = cgx.json;
    j["timings"] = {{"total_s", seconds_since(t_start)}};
    write_histogram_svg(out.file("compare.svg"), {{fmt::format("{}: tet aspect ratio", m.name),
                                                   "aspect ratio (longest edge / smallest height)",
                                                   {{"TetGen", tet.a.quality.aspect_hist},
                                                    {"TetGen + improvement", imp.a.quality.aspect_hist},
                                                    {"CGAL Mesh_3", cgx.a.quality.aspect_hist}}},
                                                  {fmt::format("{}: dihedral angles", m.name),
                                                   "dihedral angle [degrees]",
                                                   {{"TetGen", tet.a.quality.dihedral_hist},
                                                    {"TetGen + improvement", imp.a.quality.dihedral_hist},
                                                    {"CGAL Mesh_3", cgx.a.quality.dihedral_hist}}},
                                                  {fmt::format("{}: radius-edge ratio", m.name),
                                                   "circumradius / shortest edge",
                                                   {{"TetGen", tet.a.quality.radius_edge_hist},
                                                    {"TetGen + improvement", imp.a.quality.radius_edge_hist},
                                                    {"CGAL Mesh_3", cgx.a.quality.radius_edge_hist}}}});
    const RegionProperties props = region_properties(m);
    write_mesh_vtu(out.file("tetgen.vtu"), tet.run.mesh, props);
    write_mesh_vtu(out.file("tetgen_improved.vtu"), imp.run.mesh, props);
    write_mesh_vtu(out.file("cgal.vtu"), cgx.run.mesh, props);
    const std::vector<Column> cols{{"TetGen", &tet}, {"TetGen + improvement", &imp}, {"CGAL Mesh_3", &cgx}};
    write_text_file(out.file("compare.md"),
                    markdown(m, path, cols, cgx, improve, attempts, st.plc, st.geometry));
    // The page: the same section through each mesher's mesh, side by side in one column.
    std::vector<PagePicture> pictures;
    for (const Column& col : cols) {
      const std::string file = fmt::format("section_{}.svg", col.x == &tet   ? "tetgen"
                                                             : col.x == &imp ? "tetgen_improved"
                                                                             : "cgal");
      pictures.push_back(
          {fmt::format("{}: the vertical section, coloured by region, the worst tets marked", col.label),
           file,
           section_svg(col.x->run.mesh, cut_mesh(col.x->run.mesh, section, m.box), col.x->a.quality,
                       fmt::format("{} ({})", m.name, col.label))});
      write_text_file(out.file(file), pictures.back().svg);
    }
    pictures.push_back({"aspect ratio, dihedral angle and radius-edge histograms of the three meshes",
                        "compare.svg", read_svg(out.file("compare.svg"))});
    write_text_file(out.file("compare.json"), j.dump(2) + "\n");
    const std::string summary = captured_stdout([&] {
      std::cout << "sbrm compare " << path << " -> " << out_dir << "\n";
      for (const Column& col : cols) {
        const Measured* x = col.x;
        std::cout << fmt::format(
            "  {:<20} {} nodes, {} tets, {:.2f} s, {:.0f} MiB; aspect > 6: {:.2f}%, dihedral min {:.2f} deg "
            "(bound {:.3f}), {} slivers; volume error {:.2e}; Hausdorff {:.3g} m; {} wrong-sign edges\n",
            col.label, x->run.mesh.points.size(), x->run.mesh.tets.size(), x->run.seconds, x->run.peak_rss_mb,
            100 * x->a.quality.fraction_aspect_above_6, x->a.quality.dihedral_min, st.geometry.bound_deg(),
            x->a.slivers, x->a.exactness.worst_volume_rel_error, x->a.max_hausdorff(),
            x->a.dual->wrong_sign.total);
      }
      std::cout << fmt::format(
          "  wrote   {}/compare.md, compare.json, compare.svg, section_*.svg, tetgen.vtu, "
          "tetgen_improved.vtu, "
          "cgal.vtu; the page {}/index.html\n",
          out_dir, out_dir);
    });
    std::vector<std::string> files;
    for (const auto& n : out.names())
      if (std::filesystem::is_regular_file(out.file(n))) files.push_back(n);
    std::sort(files.begin(), files.end());
    write_text_file(out.file("index.html"), compare_page(j, summary, pictures, files));
    out.commit();
    std::cout << summary;
    return 0;
  });
}
#else
int compare(const std::string& path, const std::string&, const std::string&) {
  std::cerr << "error: " << path
            << ": sbrm compare needs CGAL Mesh_3, and this sbrm was built without it "
               "(configure with -DSBRM_WITH_CGAL_MESH3=ON)\n";
  return 2;
}
#endif

}  // namespace sbrm::app
