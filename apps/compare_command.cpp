// sbrm compare: TetGen and CGAL Mesh_3 on the same PLC at matched sizes, measured by the same code.

#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/meshers.hpp"
#include "apps/pipeline.hpp"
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
  MeshQuality quality;
  std::vector<SurfaceFidelity> fidelity;
  Conformity conformity;
  double conformity_tol = 0, conformity_area_tol = 0;
  WrongSignEdges wrong_sign;
  size_t slivers = 0;
  double worst_volume = 0;
  nlohmann::ordered_json json;
};

Measured measure(MesherRun run, const Plc& plc, const Model& m, const PlacedWells& none) {
  Measured x;
  x.run = std::move(run);
  const TetMesh& tm = x.run.mesh;
  check_invariants(tm);
  x.quality = measure_quality(tm);
  x.fidelity = surface_fidelity(plc, tm);
  // The same tolerance for both: CGAL's facet distance (TetGen's faces lie on the surfaces).
  x.conformity_tol = x.run.facet_distance > 0 ? x.run.facet_distance : 1e-6 * norm(m.box.extent());
  x.conformity_area_tol = x.run.facet_distance > 0 ? 5e-3 : 1e-9;
  x.conformity = boundary_conformity(plc, tm, x.conformity_tol);
  const DualMesh dual = build_dual_mesh(tm);
  const Permeability unit{std::vector<double>(tm.tets.size(), 1.0), std::vector<double>(tm.tets.size(), 1.0)};
  x.wrong_sign = count_wrong_sign_edges(tm, dual, edge_transmissibility(tm, dual, unit));
  for (const auto& t : x.quality.tets) x.slivers += t.min_dihedral_deg() < 5.0;
  x.json["mesh"] = mesh_json(x.run, plc, x.quality, m, none, x.worst_volume);
  x.json["quality"] = quality_json(x.quality);
  x.json["surface_fidelity"] = fidelity_json(x.fidelity, x.run.facet_distance);
  x.json["conformity"] = {{"ok", x.conformity.ok(x.conformity_area_tol)},
                          {"tolerance_m", x.conformity_tol},
                          {"area_rel_tolerance", x.conformity_area_tol},
                          {"max_area_rel_error", x.conformity.max_area_rel_error}};
  x.json["dual"] = {{"permeability", "isotropic, unit"},
                    {"edges", x.wrong_sign.edges},
                    {"wrong_sign_edges", x.wrong_sign.total}};
  return x;
}

double max_hausdorff(const Measured& x) {
  double w = 0;
  for (const auto& f : x.fidelity) w = std::max(w, f.symmetric);
  return w;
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
  row("aspect ratio max / mean", fmt::format("{:.3g} / {:.3g}", t.quality.aspect_max, t.quality.aspect_mean),
      fmt::format("{:.3g} / {:.3g}", c.quality.aspect_max, c.quality.aspect_mean));
  row("tets with aspect ratio > 6", fmt::format("{:.2f}%", 100 * t.quality.fraction_aspect_above_6),
      fmt::format("{:.2f}%", 100 * c.quality.fraction_aspect_above_6));
  row("dihedral min / max [deg]",
      fmt::format("{:.2f} / {:.2f}", t.quality.dihedral_min, t.quality.dihedral_max),
      fmt::format("{:.2f} / {:.2f}", c.quality.dihedral_min, c.quality.dihedral_max));
  row("slivers (dihedral < 5 deg)", fmt::format("{}", t.slivers), fmt::format("{}", c.slivers));
  row("radius-edge max", fmt::format("{:.3g}", t.quality.radius_edge_max),
      fmt::format("{:.3g}", c.quality.radius_edge_max));
  row("worst region volume error", fmt::format("{:.2e}", t.worst_volume),
      fmt::format("{:.2e}", c.worst_volume));
  row("max Hausdorff distance to the surfaces [m]", fmt::format("{:.3g}", max_hausdorff(t)),
      fmt::format("{:.3g}", max_hausdorff(c)));
  row("boundary conformity", t.conformity.ok(t.conformity_area_tol) ? "ok" : "failed",
      fmt::format("{} (within {:.3g} m, area {:.1f}%)",
                  c.conformity.ok(c.conformity_area_tol) ? "ok" : "failed", c.conformity_tol,
                  100 * c.conformity_area_tol));
  row("CVFEM wrong-sign edges (isotropic K)", fmt::format("{} of {}", t.wrong_sign.total, t.wrong_sign.edges),
      fmt::format("{} of {}", c.wrong_sign.total, c.wrong_sign.edges));
  s += "\n## Region volumes [m^3]\n\n| region | exact (PLC) | TetGen | CGAL |\n|---|---:|---:|---:|\n";
  for (size_t r = 0; r < t.quality.regions.size() && r < c.quality.regions.size(); ++r) {
    const auto& j = t.json["mesh"]["regions"][r];
    s += fmt::format("| {} | {:.9g} | {:.9g} | {:.9g} |\n", t.quality.regions[r].name,
                     j["exact_volume"].get<double>(), t.quality.regions[r].volume,
                     c.quality.regions[r].volume);
  }
  s += fmt::format(
      "\n## Surface fidelity: symmetric Hausdorff distance [m] (CGAL facet distance {:.3g} m)\n\n"
      "| surface | TetGen | CGAL | CGAL's worst point |\n|---|---:|---:|---|\n",
      c.run.facet_distance);
  for (size_t k = 0; k < t.fidelity.size() && k < c.fidelity.size(); ++k)
    s += fmt::format("| {} | {:.3g} | {:.3g} | ({:.0f}, {:.0f}, {:.0f}) |\n", t.fidelity[k].name,
                     t.fidelity[k].symmetric, c.fidelity[k].symmetric, c.fidelity[k].where.x,
                     c.fidelity[k].where.y, c.fidelity[k].where.z);
  s += "\nHistograms: compare.svg (aspect ratio, dihedral angles, radius-edge ratio; fractions of each "
       "mesh's tets).\n";
  return s;
}

}  // namespace

int compare(const std::string& path, const std::string& out_dir) {
  const auto t_start = Clock::now();
  try {
    Model m = read_model(path);
    nlohmann::ordered_json timings;
    SurfaceStages st = surface_stages(m, timings);
    if (!st.check.ok()) return report_plc_problems(m, st, "compare");
    m.wells.clear();  // the same PLC for both meshers: Mesh_3 takes no interior well points
    const PlacedWells none;
    Measured tet = measure(run_tetgen(m, st.plc, none), st.plc, m, none);
    // CGAL at the model's criteria, then sizes scaled by (count ratio)^(1/3) until the counts match.
    CgalMeshOptions o = m.mesh.cgal;
    const CgalCriteria base = cgal_criteria(o, m.edge_length());
    o.edge_size = base.edge_size;
    o.facet_size = base.facet_size;
    o.cell_size = base.cell_size;
    o.facet_distance = base.facet_distance;
    nlohmann::ordered_json attempts = nlohmann::ordered_json::array();
    MesherRun cg;
    for (int k = 0;; ++k) {
      cg = run_cgal(m, st.plc, none, &o);
      const double ratio =
          static_cast<double>(cg.mesh.tets.size()) / static_cast<double>(tet.run.mesh.tets.size());
      attempts.push_back({{"facet_size_m", o.facet_size},
                          {"cell_size_m", o.cell_size},
                          {"edge_size_m", o.edge_size},
                          {"tets", cg.mesh.tets.size()},
                          {"ratio_to_tetgen", ratio},
                          {"seconds", cg.seconds}});
      std::cerr << fmt::format("sbrm compare: CGAL run {}: {} tets ({:.2f} x TetGen's {})\n", k + 1,
                               cg.mesh.tets.size(), ratio, tet.run.mesh.tets.size());
      if (std::abs(ratio - 1) <= kMatch) break;
      if (k + 1 == kMaxAttempts)
        throw MeshingFailed(
            fmt::format("CGAL's tet count did not come within {:.0f}% of TetGen's ({}) in {} runs "
                        "(last: {}); set mesh.cgal sizes by hand",
                        100 * kMatch, tet.run.mesh.tets.size(), kMaxAttempts, cg.mesh.tets.size()));
      const double f = std::clamp(std::cbrt(ratio), 0.5, 2.0);
      o.facet_size *= f;
      o.cell_size *= f;
      o.edge_size *= f;
    }
    Measured cgx = measure(std::move(cg), st.plc, m, none);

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
          {{"TetGen", tet.quality.aspect_hist}, {"CGAL Mesh_3", cgx.quality.aspect_hist}}},
         {fmt::format("{}: dihedral angles", m.name),
          "dihedral angle [degrees]",
          {{"TetGen", tet.quality.dihedral_hist}, {"CGAL Mesh_3", cgx.quality.dihedral_hist}}},
         {fmt::format("{}: radius-edge ratio", m.name),
          "circumradius / shortest edge",
          {{"TetGen", tet.quality.radius_edge_hist}, {"CGAL Mesh_3", cgx.quality.radius_edge_hist}}}});
    RegionProperties props;
    for (const auto& r : m.regions) {
      props.kh_md.push_back(r.kh_md);
      props.kv_md.push_back(r.kh_md * r.kv_kh);
      props.porosity.push_back(r.porosity);
    }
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
          x->run.label, x->run.mesh.points.size(), x->run.mesh.tets.size(), x->run.seconds,
          x->run.peak_rss_mb, 100 * x->quality.fraction_aspect_above_6, x->quality.dihedral_min, x->slivers,
          x->worst_volume, max_hausdorff(*x), x->wrong_sign.total);
    std::cout << fmt::format("  wrote   {}/compare.md, compare.json, compare.svg, tetgen.vtu, cgal.vtu\n",
                             out_dir);
    return 0;
  } catch (const InvalidInput& e) {
    return report_invalid(e, path, "compare");
  } catch (const MeshingFailed& e) {
    std::cerr << "error: " << path << ": meshing failed: " << e.what()
              << "\nsbrm compare: nothing was written\n";
    return 3;
  }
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
