// sbrm compare: TetGen and CGAL Mesh_3 on the same PLC at matched sizes, measured by the same code.

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/failure.hpp"
#include "apps/meshers.hpp"
#include "apps/pipeline.hpp"
#include "apps/report_json.hpp"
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
  x.json["dual"] = wrong_sign_json(*x.a.wrong_sign);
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

std::string markdown(const Model& m, const std::string& path, const Measured& t, const Measured& c,
                     const nlohmann::ordered_json& attempts) {
  std::string s = fmt::format(
      "# sbrm compare: {}\n\nModel `{}`; both meshers on the same PLC (wells left out), "
      "measured by the same code (core/quality, meshing/surface_fidelity, meshing/conformity, "
      "solver/cvfem).\n\n",
      m.name, path);
  s += fmt::format(
      "- TetGen: `{}`\n- CGAL: {}\n- size matching: {} CGAL run(s); tet counts within {:.0f}% when the "
      "last ratio lies in [{:.2f}, {:.2f}]\n\n",
      t.run.options, c.run.options, attempts.size(), 100 * kMatch, 1 - kMatch, 1 + kMatch);
  s += "| | TetGen | CGAL Mesh_3 |\n|---|---:|---:|\n";
  auto row = [&](const std::string& name, const std::string& a, const std::string& b) {
    s += fmt::format("| {} | {} | {} |\n", name, a, b);
  };
  row("nodes", fmt::format("{}", t.run.mesh.points.size()), fmt::format("{}", c.run.mesh.points.size()));
  row("tets", fmt::format("{}", t.run.mesh.tets.size()), fmt::format("{}", c.run.mesh.tets.size()));
  row("wall time [s]", fmt::format("{:.2f}", t.run.seconds), fmt::format("{:.2f}", c.run.seconds));
  row("peak memory [MiB]", fmt::format("{:.0f}", t.run.peak_rss_mb),
      fmt::format("{:.0f}", c.run.peak_rss_mb));
  row("aspect ratio max / mean",
      fmt::format("{:.3g} / {:.3g}", t.a.quality.aspect_max, t.a.quality.aspect_mean),
      fmt::format("{:.3g} / {:.3g}", c.a.quality.aspect_max, c.a.quality.aspect_mean));
  row("tets with aspect ratio > 6", fmt::format("{:.2f}%", 100 * t.a.quality.fraction_aspect_above_6),
      fmt::format("{:.2f}%", 100 * c.a.quality.fraction_aspect_above_6));
  row("dihedral min / max [deg]",
      fmt::format("{:.2f} / {:.2f}", t.a.quality.dihedral_min, t.a.quality.dihedral_max),
      fmt::format("{:.2f} / {:.2f}", c.a.quality.dihedral_min, c.a.quality.dihedral_max));
  row("slivers (dihedral < 5 deg)", fmt::format("{}", t.a.slivers), fmt::format("{}", c.a.slivers));
  row("radius-edge max", fmt::format("{:.3g}", t.a.quality.radius_edge_max),
      fmt::format("{:.3g}", c.a.quality.radius_edge_max));
  row("worst region volume error", fmt::format("{:.2e}", t.a.exactness.worst_volume_rel_error),
      fmt::format("{:.2e}", c.a.exactness.worst_volume_rel_error));
  row("max Hausdorff distance to the surfaces [m]", fmt::format("{:.3g}", t.a.max_hausdorff()),
      fmt::format("{:.3g}", c.a.max_hausdorff()));
  row("boundary conformity", t.a.conformity.ok(t.a.tolerance.area_rel) ? "ok" : "failed",
      fmt::format("{} (within {:.3g} m, area {:.1f}%)",
                  c.a.conformity.ok(c.a.tolerance.area_rel) ? "ok" : "failed", c.a.tolerance.distance_m,
                  100 * c.a.tolerance.area_rel));
  row("CVFEM wrong-sign edges (isotropic K)",
      fmt::format("{} of {}", t.a.wrong_sign->total, t.a.wrong_sign->edges),
      fmt::format("{} of {}", c.a.wrong_sign->total, c.a.wrong_sign->edges));
  s += "\n## Region volumes [m^3]\n\n| region | exact (PLC) | TetGen | CGAL |\n|---|---:|---:|---:|\n";
  for (size_t r = 0; r < t.a.quality.regions.size() && r < c.a.quality.regions.size(); ++r) {
    s += fmt::format("| {} | {:.9g} | {:.9g} | {:.9g} |\n", t.a.quality.regions[r].name, t.a.exact_volume[r],
                     t.a.quality.regions[r].volume, c.a.quality.regions[r].volume);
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

}  // namespace

int compare(const std::string& path, const std::string& out_dir) {
  return run_command("compare", path, out_dir, [&] {
    const auto t_start = Clock::now();
    Model m = read_model(path);
    print_model_warnings(m);
    nlohmann::ordered_json timings;
    SurfaceStages st = surface_stages(m, timings);
    if (!st.check.ok()) return fail_plc_check(m, st, "compare", out_dir);
    m.wells.clear();  // the same PLC for both meshers: Mesh_3 takes no interior well points
    const PlacedWells none;
    Measured tet = measure(run_tetgen(m, st.plc, none), st.plc, m, none);
    nlohmann::ordered_json attempts = nlohmann::ordered_json::array();
    Measured cgx =
        measure(cgal_at_matched_count(m, st.plc, tet.run.mesh.tets.size(), attempts), st.plc, m, none);

    OutputDir out(out_dir);
    nlohmann::ordered_json j;
    j["sbrm_version"] = SBRM_VERSION;
    j["command"] = "compare";
    j["model"] = {{"file", path}, {"name", m.name}};
    j["plc"] = plc_json(st);
    j["size_matching"] = {{"target", fmt::format("CGAL tets within {:.0f}% of TetGen's", 100 * kMatch)},
                          {"attempts", attempts}};
    j["tetgen"] = tet.json;
    j["cgal"] = cgx.json;
    j["timings"] = {{"total_s", seconds_since(t_start)}};
    write_histogram_svg(
        out.file("compare.svg"),
        {{fmt::format("{}: tet aspect ratio", m.name),
          "aspect ratio (longest edge / smallest height)",
          {{"TetGen", tet.a.quality.aspect_hist}, {"CGAL Mesh_3", cgx.a.quality.aspect_hist}}},
         {fmt::format("{}: dihedral angles", m.name),
          "dihedral angle [degrees]",
          {{"TetGen", tet.a.quality.dihedral_hist}, {"CGAL Mesh_3", cgx.a.quality.dihedral_hist}}},
         {fmt::format("{}: radius-edge ratio", m.name),
          "circumradius / shortest edge",
          {{"TetGen", tet.a.quality.radius_edge_hist}, {"CGAL Mesh_3", cgx.a.quality.radius_edge_hist}}}});
    const RegionProperties props = region_properties(m);
    write_mesh_vtu(out.file("tetgen.vtu"), tet.run.mesh, props);
    write_mesh_vtu(out.file("cgal.vtu"), cgx.run.mesh, props);
    write_text_file(out.file("compare.md"), markdown(m, path, tet, cgx, attempts));
    write_text_file(out.file("compare.json"), j.dump(2) + "\n");
    out.commit();
    std::cout << "sbrm compare " << path << " -> " << out_dir << "\n";
    for (const Measured* x : {&tet, &cgx})
      std::cout << fmt::format(
          "  {:<7} {} nodes, {} tets, {:.2f} s, {:.0f} MiB; aspect > 6: {:.2f}%, dihedral min {:.2f} deg, "
          "{} slivers; volume error {:.2e}; Hausdorff {:.3g} m; {} wrong-sign edges\n",
          label(x->run.mesher), x->run.mesh.points.size(), x->run.mesh.tets.size(), x->run.seconds,
          x->run.peak_rss_mb, 100 * x->a.quality.fraction_aspect_above_6, x->a.quality.dihedral_min,
          x->a.slivers, x->a.exactness.worst_volume_rel_error, x->a.max_hausdorff(), x->a.wrong_sign->total);
    std::cout << fmt::format("  wrote   {}/compare.md, compare.json, compare.svg, tetgen.vtu, cgal.vtu\n",
                             out_dir);
    return 0;
  });
}
#else
int compare(const std::string& path, const std::string&) {
  std::cerr << "error: " << path
            << ": sbrm compare needs CGAL Mesh_3, and this sbrm was built without it "
               "(configure with -DSBRM_WITH_CGAL_MESH3=ON)\n";
  return 2;
}
#endif

}  // namespace sbrm::app
