// sbrm mesh / run: the TetGen path from the model to the measured, written tet mesh.

#include <fmt/format.h>

#include <cmath>
#include <future>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/meshers.hpp"
#include "apps/pipeline.hpp"
#include "apps/simulate_stage.hpp"
#include "core/io/output_dir.hpp"
#include "core/io/tet_mesh_readers.hpp"
#include "core/io/tet_mesh_writers.hpp"
#include "core/quality.hpp"
#include "meshing/conformity.hpp"
#include "meshing/plc_writers.hpp"
#include "meshing/surface_fidelity.hpp"
#ifdef SBRM_WITH_CGAL_MESH3
#include "meshing/cgal_mesh3_backend.hpp"
#endif
#include "meshing/tetgen_backend.hpp"
#include "meshing/wells.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"

namespace sbrm::app {

namespace {

nlohmann::ordered_json hist_json(const Histogram& h) {
  return {{"edges", h.edges}, {"counts", h.counts}, {"below", h.below}, {"total", h.total}};
}

}  // namespace

nlohmann::ordered_json quality_json(const MeshQuality& q) {
  nlohmann::ordered_json j;
  j["aspect_ratio"] = {{"definition", "longest edge / smallest height (TetGen); equilateral 1.2247"},
                       {"max", q.aspect_max},
                       {"mean", q.aspect_mean},
                       {"fraction_above_6", q.fraction_aspect_above_6},
                       {"histogram", hist_json(q.aspect_hist)}};
  j["dihedral_deg"] = {
      {"min", q.dihedral_min}, {"max", q.dihedral_max}, {"histogram", hist_json(q.dihedral_hist)}};
  j["radius_edge"] = {{"definition", "circumradius / shortest edge; equilateral 0.6124"},
                      {"max", q.radius_edge_max},
                      {"histogram", hist_json(q.radius_edge_hist)}};
  j["volume_min_m3"] = q.volume_min;
  j["volume_total_m3"] = q.volume_total;
  return j;
}

void write_quality_files(OutputDir& out, const TetMesh& mesh, const MeshQuality& q,
                         const std::string& title) {
  fmt::memory_buffer csv;
  fmt::format_to(std::back_inserter(csv),
                 "tet,region,volume_m3,aspect_ratio,radius_edge,min_dihedral_deg,max_dihedral_deg\n");
  for (size_t t = 0; t < q.tets.size(); ++t) {
    const TetQuality& tq = q.tets[t];
    fmt::format_to(std::back_inserter(csv), "{},{},{:.10g},{:.6g},{:.6g},{:.6g},{:.6g}\n", t,
                   mesh.tet_region[t], tq.volume, tq.aspect_ratio, tq.radius_edge, tq.min_dihedral_deg(),
                   tq.max_dihedral_deg());
  }
  write_text_file(out.file("quality.csv"), fmt::to_string(csv));
  write_histogram_svg(out.file("quality.svg"),
                      {{fmt::format("{}: tet aspect ratio (TetGen's, paper figure 8)", title),
                        "aspect ratio (longest edge / smallest height)",
                        {{"tets", q.aspect_hist}}},
                       {fmt::format("{}: dihedral angles", title),
                        "dihedral angle [degrees]",
                        {{"dihedral angles", q.dihedral_hist}}}});
}

namespace {

MesherRun mesher_run(TetMesh&& mesh, const PlacedWells& wells, const char* mesher, const char* label,
                     std::string options, double seconds, double peak_rss_mb) {
  MesherRun r;
  r.mesh = std::move(mesh);
  r.mesh.well_names = wells.names;
  r.mesher = mesher;
  r.label = label;
  r.options = std::move(options);
  r.seconds = seconds;
  r.peak_rss_mb = peak_rss_mb;
  return r;
}

}  // namespace

MesherRun run_tetgen(const Model& m, const Plc& plc, const PlacedWells& wells, double max_volume_scale) {
  TetgenExtras extras;
  extras.points = wells.extra_points;
  extras.point_well = wells.extra_point_well;
  if (!m.wells.empty()) {
    const double size = m.mesh.well_size > 0 ? m.mesh.well_size : m.well_spacing();
    extras.point_size = well_sizing(plc, wells, size, m.mesh.well_growth, m.edge_length());
  }
  for (const auto& r : m.regions) extras.region_max_volume.push_back(r.max_volume * max_volume_scale);
  TetgenOptions to;
  to.quality = m.mesh.tetgen.quality;
  to.radius_edge = m.mesh.tetgen.radius_edge;
  to.min_dihedral = m.mesh.tetgen.min_dihedral;
  to.max_volume = m.mesh.tetgen.max_volume * max_volume_scale;
  to.keep_surface = m.mesh.tetgen.keep_surface;
  to.time_limit_s = m.mesh.tetgen.time_limit_s;
  TetgenRun t = tetgen_mesh(plc, extras, to);
  MesherRun r =
      mesher_run(std::move(t.mesh), wells, "tetgen", "TetGen", "-" + t.switches, t.seconds, t.peak_rss_mb);
  for (const auto& nodes : wells.nodes) {
    r.well_nodes.emplace_back();
    for (const auto& n : nodes) r.well_nodes.back().push_back(n.point);
  }
  return r;
}

#ifdef SBRM_WITH_CGAL_MESH3
MesherRun run_cgal(const Model& m, const Plc& plc, const PlacedWells& wells,
                   const CgalMeshOptions* override_options) {
  const CgalMeshOptions& o = override_options ? *override_options : m.mesh.cgal;
  CgalRun c = cgal_mesh(plc, o, m.edge_length());
  MesherRun r = mesher_run(std::move(c.mesh), wells, "cgal", "CGAL", "Mesh_3: " + c.description, c.seconds,
                           c.peak_rss_mb);
  r.facet_distance = c.criteria.facet_distance;
  r.restricted_facets_off_boundary = c.restricted_facets_off_boundary;
  r.faces_labelled_by_neighbours = c.faces_labelled_by_neighbours;
  if (c.faces_unlabelled > 0)
    throw MeshingFailed(
        fmt::format("CGAL Mesh_3 left {} faces between regions that no model surface reaches; the "
                    "mesh does not follow the model's surfaces there",
                    c.faces_unlabelled));
  r.parallel = c.parallel;
  // Mesh_3 takes no interior points: each well node goes to the nearest mesh node.
  for (const auto& nodes : wells.nodes) {
    r.well_nodes.emplace_back();
    for (const auto& n : nodes) {
      Index best = 0;
      double d = INFINITY;
      for (size_t i = 0; i < r.mesh.points.size(); ++i)
        if (const double e = dot(r.mesh.points[i] - n.position, r.mesh.points[i] - n.position); e < d) {
          d = e;
          best = static_cast<Index>(i);
        }
      r.well_nodes.back().push_back(best);
      r.well_snap_m = std::max(r.well_snap_m, std::sqrt(d));
    }
  }
  for (size_t w = 0; w < r.well_nodes.size(); ++w)
    for (Index i : r.well_nodes[w]) r.mesh.point_well[i] = static_cast<int>(w);
  return r;
}
#else
MesherRun run_cgal(const Model&, const Plc&, const PlacedWells&, const CgalMeshOptions*) {
  throw InvalidInput(
      "--mesher cgal: this sbrm was built without CGAL Mesh_3 (configure with -DSBRM_WITH_CGAL_MESH3=ON)");
}
#endif

nlohmann::ordered_json mesh_json(const MesherRun& run, const Plc& plc, const MeshQuality& q, const Model& m,
                                 const PlacedWells& wells, double& worst_rel) {
  nlohmann::ordered_json regions = nlohmann::ordered_json::array();
  worst_rel = 0;
  for (const auto& rv : q.regions) {
    const double exact = plc.region_volume[rv.id];
    const double rel = exact > 0 ? std::abs(rv.volume - exact) / exact : 0.0;
    worst_rel = std::max(worst_rel, rel);
    regions.push_back({{"id", rv.id},
                       {"name", rv.name},
                       {"tets", rv.tets},
                       {"volume", rv.volume},
                       {"exact_volume", exact},
                       {"volume_rel_error", rel}});
  }
  nlohmann::ordered_json jw = nlohmann::ordered_json::array();
  for (size_t w = 0; w < wells.nodes.size(); ++w) {
    double gap = 0;
    for (size_t k = 1; k < run.well_nodes[w].size(); ++k)
      gap = std::max(
          gap, distance(run.mesh.points[run.well_nodes[w][k - 1]], run.mesh.points[run.well_nodes[w][k]]));
    jw.push_back({{"id", w},
                  {"name", m.wells[w].name},
                  {"type", m.wells[w].kind == WellKind::Injector ? "injector" : "producer"},
                  {"pressure_bar", m.wells[w].pressure_bar},
                  {"nodes", run.well_nodes[w].size()},
                  {"max_node_spacing_m", gap},
                  {"spacing_m", m.well_spacing()}});
  }
  size_t slivers = 0;
  for (const auto& t : q.tets) slivers += t.min_dihedral_deg() < 5.0;
  return {{"mesher", run.mesher},
          {"options", run.options},
          {"nodes", run.mesh.points.size()},
          {"tets", run.mesh.tets.size()},
          {"faces", run.mesh.faces.size()},
          {"regions", regions},
          {"max_volume_rel_error", worst_rel},
          {"slivers_below_5deg", slivers},
          {"wells", jw},
          {"well_crossings", run.mesher == "tetgen" ? wells.crossings : 0},
          {"well_snap_max_m", run.well_snap_m},
          {"restricted_facets_off_boundary", run.restricted_facets_off_boundary},
          {"faces_labelled_by_neighbours", run.faces_labelled_by_neighbours},
          {"mesher_s", run.seconds},
          {"peak_rss_mb", run.peak_rss_mb},
          {"parallel", run.parallel}};
}

nlohmann::ordered_json fidelity_json(const std::vector<SurfaceFidelity>& f, double facet_distance) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  double worst = 0;
  for (const auto& s : f) {
    a.push_back({{"name", s.name},
                 {"mesh_faces", s.mesh_faces},
                 {"mesh_to_surface_m", s.mesh_to_surface},
                 {"surface_to_mesh_m", s.surface_to_mesh},
                 {"hausdorff_m", s.symmetric},
                 {"where", {s.where.x, s.where.y, s.where.z}},
                 {"samples", s.samples}});
    worst = std::max(worst, s.symmetric);
  }
  return {{"definition",
           "Hausdorff distances between each surface and the mesh faces carrying its marker, on dense "
           "barycentric samples of both (CGAL AABB trees)"},
          {"facet_distance_m", facet_distance},
          {"max_hausdorff_m", worst},
          {"surfaces", a}};
}

int mesh(const std::string& path, const std::string& out_dir, const std::string& mesher,
         const char* command) {
  const auto t_start = Clock::now();
  nlohmann::ordered_json timings;
  try {
    if (mesher != "tetgen" && mesher != "cgal")
      throw InvalidInput(fmt::format("--mesher {}: expected tetgen or cgal", mesher));
#ifndef SBRM_WITH_CGAL_MESH3
    if (mesher == "cgal")
      throw InvalidInput(
          "--mesher cgal: this sbrm was built without CGAL Mesh_3 (configure with "
          "-DSBRM_WITH_CGAL_MESH3=ON)");
#endif
    auto t0 = Clock::now();
    const Model m = read_model(path);
    timings["parse_s"] = seconds_since(t0);
    SurfaceStages st = surface_stages(m, timings);
    if (!st.check.ok()) return report_plc_problems(m, st, command);

    t0 = Clock::now();
    Plc plc = st.plc;  // the wells split its facets where they cross them (TetGen's input)
    const PlacedWells wells = place_wells(m, plc);
    timings["wells_s"] = seconds_since(t0);
    MesherRun run = mesher == "tetgen" ? run_tetgen(m, plc, wells) : run_cgal(m, st.plc, wells);
    if (mesher == "cgal") plc = st.plc;  // CGAL meshed the PLC without the well crossings
    timings["mesher_s"] = run.seconds;
    timings[mesher + "_s"] = run.seconds;
    TetMesh& tm = run.mesh;
    check_invariants(tm);

    // The mesh-file writers need only the mesh: they start now and run while the quality and
    // the conformity are measured (names are registered first, in their order).
    const auto t_write = Clock::now();
    OutputDir out(out_dir);
    RegionProperties props;
    for (const auto& r : m.regions) {
      props.kh_md.push_back(r.kh_md);
      props.kv_md.push_back(r.kh_md * r.kv_kh);
      props.porosity.push_back(r.porosity);
    }
    const auto f_vtu = out.file("mesh.vtu"), f_msh = out.file("mesh.msh"), base = out.file("mesh");
    out.file("mesh.node");
    out.file("mesh.ele");
    out.file("mesh.face");
    out.file("quality.csv");
    out.file("quality.svg");
    const auto f_wells = out.file("wells.csv"), f_surface = out.file("surface.vtu"),
               f_poly = out.file("model.poly");
    // q is declared before the jobs that read it: when an exception (std::bad_alloc under a memory
    // limit) leaves this scope, the futures' destructors wait for the writers before q is freed.
    MeshQuality q;
    std::vector<std::future<void>> jobs;
    jobs.push_back(std::async(std::launch::async, [&] { write_mesh_vtu(f_vtu, tm, props); }));
    jobs.push_back(std::async(std::launch::async, [&] { write_msh41(f_msh, tm); }));
    jobs.push_back(std::async(std::launch::async, [&] { write_tetgen_files(base, tm); }));
    jobs.push_back(std::async(std::launch::async, [&] {
      std::string wcsv = "well,name,type,node,mesh_node,x_m,y_m,z_m,surface\n";
      for (size_t w = 0; w < wells.nodes.size(); ++w)
        for (size_t k = 0; k < wells.nodes[w].size(); ++k) {
          const WellNode& n = wells.nodes[w][k];
          wcsv += fmt::format("{},{},{},{},{},{:.10g},{:.10g},{:.10g},{}\n", w, m.wells[w].name,
                              m.wells[w].kind == WellKind::Injector ? "injector" : "producer", k,
                              run.well_nodes[w][k], n.position.x, n.position.y, n.position.z,
                              n.surface >= 0 ? plc.surfaces[n.surface].name : "");
        }
      write_text_file(f_wells, wcsv);
      write_surface_vtu(f_surface, st.surface, st.plc);
      write_poly(f_poly, plc);
    }));
    t0 = Clock::now();
    q = measure_quality(tm);
    timings["quality_s"] = seconds_since(t0);
    t0 = Clock::now();
    const std::vector<SurfaceFidelity> fidelity =
        mesher == "cgal" ? surface_fidelity(st.plc, tm) : std::vector<SurfaceFidelity>{};
    if (mesher == "cgal") timings["fidelity_s"] = seconds_since(t0);
    jobs.push_back(std::async(std::launch::async,
                              [&] { write_quality_files(out, tm, q, m.name.empty() ? "mesh" : m.name); }));
    t0 = Clock::now();
    // TetGen keeps the surfaces exactly; CGAL approximates them within its facet distance.
    const double conf_tol = mesher == "cgal" ? run.facet_distance : 1e-6 * norm(m.box.extent());
    const double conf_area_tol = mesher == "cgal" ? 5e-3 : 1e-9;
    const Conformity conf = boundary_conformity(plc, tm, conf_tol);
    timings["conformity_s"] = seconds_since(t0);
    t0 = t_write;
    for (auto& j : jobs) j.get();  // rethrows a writer's error
    timings["write_s"] = seconds_since(t0);
    const double mesh_stages_s = seconds_since(t_start);  // everything up to here: the meshing path
    // sbrm simulate, and sbrm run on a model with a simulated time: the flow on this mesh.
    const bool simulate = std::string_view(command) == "simulate" ||
                          (std::string_view(command) == "run" && m.simulation.end_time_s > 0);
    nlohmann::ordered_json sim;
    if (simulate) {
      std::vector<std::vector<Index>> well_nodes = run.well_nodes;
      for (auto& nodes : well_nodes) {  // snapped CGAL nodes can repeat
        std::sort(nodes.begin(), nodes.end());
        nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
      }
      sim = simulate_stage(m, tm, well_nodes, out, timings);
    }
    timings["total_s"] = seconds_since(t_start);
    // Our own meshing stages (parse, sampling, PLC, checks, wells, quality, writers) beside the mesher's
    // call.
    const double outside = mesh_stages_s - run.seconds;
    timings["outside_" + mesher + "_s"] = outside;
    timings["outside_over_" + mesher] = run.seconds > 0 ? outside / run.seconds : 0.0;

    nlohmann::ordered_json r;
    r["sbrm_version"] = SBRM_VERSION;
    r["command"] = command;
    r["model"] = {{"file", path}, {"name", m.name}};
    r["plc"] = plc_json(st);
    double worst_rel = 0;
    r["mesh"] = mesh_json(run, st.plc, q, m, wells, worst_rel);
    if (!fidelity.empty()) r["surface_fidelity"] = fidelity_json(fidelity, run.facet_distance);
    r["quality"] = quality_json(q);
    if (simulate) {
      r["dual"] = sim["dual"];
      sim.erase("dual");
      r["simulation"] = sim;
    }
    nlohmann::ordered_json cs = nlohmann::ordered_json::array();
    for (const auto& s : conf.surfaces)
      cs.push_back({{"name", s.name},
                    {"plc_area_m2", s.plc_area},
                    {"mesh_area_m2", s.mesh_area},
                    {"faces", s.faces},
                    {"faces_off_surface", s.faces_off_surface},
                    {"facets_uncovered", s.facets_uncovered}});
    r["conformity"] = {{"ok", conf.ok(conf_area_tol)},
                       {"tolerance_m", conf_tol},
                       {"area_rel_tolerance", conf_area_tol},
                       {"max_area_rel_error", conf.max_area_rel_error},
                       {"surfaces", cs}};
    r["timings"] = timings;
    r["files"] = {"mesh.vtu",    "mesh.msh",  "mesh.node",   "mesh.ele",   "mesh.face",  "quality.csv",
                  "quality.svg", "wells.csv", "surface.vtu", "model.poly", "report.json"};
    write_text_file(out.file("report.json"), r.dump(2) + "\n");
    out.commit();

    if (simulate) {
      std::cout << fmt::format(
          "  simulate  {} steps to t = {:g} s, {} pressure solves; mass balance {:.1e}; Sw in [{:.6g}, "
          "{:.6g}]; "
          "{} wrong-sign edges of {}\n",
          sim["steps"].get<size_t>(), sim["time_s"].get<double>(), sim["pressure_solves"].get<size_t>(),
          sim["mass_balance_rel"].get<double>(), sim["sw_min"].get<double>(), sim["sw_max"].get<double>(),
          r["dual"]["wrong_sign_edges"].get<size_t>(), r["dual"]["edges"].get<size_t>());
      if (sim.contains("l1_error_m"))
        std::cout << fmt::format("  Buckley-Leverett L1 error {:.4g} m (front at {:.4g} m)\n",
                                 sim["l1_error_m"].get<double>(),
                                 sim["buckley_leverett"]["front_position_m"].get<double>());
    }
    // TetGen keeps the PLC exactly: its region volumes match the exact PLC volumes to ~1e-14 and its
    // faces cover every facet. When they do not, the mesh is wrong somewhere (seen: tets in the
    // wrong region where two surfaces lie micrometres apart) and the user must hear it.
    if (mesher == "tetgen" && (worst_rel > 1e-9 || !conf.ok(conf_area_tol)))
      std::cerr << fmt::format(
          "warning: {}: the TetGen mesh does not reproduce the model exactly (worst region volume "
          "error {:.2e}, conformity {}): tets may carry the wrong region where surfaces nearly "
          "touch; mesh.tetgen.keep_surface: true (TetGen -Y) keeps the surfaces as they are; "
          "see report.json mesh.regions and conformity\n",
          path, worst_rel, conf.ok(conf_area_tol) ? "ok" : "failed");
    std::cout << "sbrm " << command << " " << path << " -> " << out_dir << "\n";
    print_model_line(m);
    print_plc_lines(st);
    std::cout << fmt::format(
        "  wells     {} wells, {} nodes inside the model, {} surface crossings inserted (spacing {:g} m)\n",
        m.wells.size(), wells.extra_points.size(), wells.crossings, m.well_spacing());
    std::cout << fmt::format("  {:<9} {}: {} nodes, {} tets in {:.2f} s (peak {:.0f} MiB)\n", run.label,
                             run.options, tm.points.size(), tm.tets.size(), run.seconds, run.peak_rss_mb);
    if (!fidelity.empty()) {
      double worst = 0;
      for (const auto& f : fidelity) worst = std::max(worst, f.symmetric);
      std::cout << fmt::format(
          "  fidelity  worst symmetric Hausdorff distance {:.3g} m (facet_distance {:.3g} m)\n", worst,
          run.facet_distance);
    }
    std::cout << fmt::format(
        "  quality   aspect ratio max {:.3g}, {:.2f}% above 6; dihedral {:.2f}..{:.2f} deg; radius-edge max "
        "{:.3g}\n",
        q.aspect_max, 100 * q.fraction_aspect_above_6, q.dihedral_min, q.dihedral_max, q.radius_edge_max);
    std::cout << fmt::format(
        "  volumes   worst region volume error {:.2e} relative to the exact PLC volumes; conformity {}\n",
        worst_rel, conf.ok(conf_area_tol) ? "ok" : "FAILED");
    std::cout << fmt::format(
        "  time      {:.2f} s in all; meshing {:.2f} s, of which {:.2f} s outside {} ({:.0f}% of its time)\n",
        timings["total_s"].get<double>(), mesh_stages_s, outside, run.label,
        100 * timings["outside_over_" + mesher].get<double>());
    std::cout << fmt::format(
        "  wrote     {}/mesh.vtu, mesh.msh, mesh.node/.ele/.face, quality.csv/.svg, wells.csv, report.json\n",
        out_dir);
    return 0;
  } catch (const InvalidInput& e) {
    return report_invalid(e, path, command);
  } catch (const NotConverged& e) {
    std::cerr << "error: " << path << ": the simulation did not converge: " << e.what() << "\n";
    std::cerr << fmt::format("sbrm {}: nothing was written\n", command);
    return 4;
  } catch (const MeshingFailed& e) {
    std::cerr << "error: " << path << ": meshing failed: " << e.what() << "\n";
    std::cerr << fmt::format("sbrm {}: nothing was written\n", command);
    return 3;
  }
}

int quality(const std::string& mesh_path, const std::string& out_dir) {
  const auto t0 = Clock::now();
  try {
    const TetMesh m = read_tet_mesh(mesh_path);
    check_invariants(m);
    const MeshQuality q = measure_quality(m);
    nlohmann::ordered_json r;
    r["sbrm_version"] = SBRM_VERSION;
    r["command"] = "quality";
    r["input"] = mesh_path;
    nlohmann::ordered_json regions = nlohmann::ordered_json::array();
    for (const auto& rv : q.regions)
      regions.push_back({{"id", rv.id}, {"name", rv.name}, {"tets", rv.tets}, {"volume", rv.volume}});
    r["mesh"] = {
        {"nodes", m.points.size()}, {"tets", m.tets.size()}, {"faces", m.faces.size()}, {"regions", regions}};
    r["quality"] = quality_json(q);
    // CVFEM's mesh-quality figure: edges whose assembled coefficient has the wrong sign, here for
    // an isotropic unit permeability (a property of the mesh alone; sbrm simulate reports it for
    // the model's own K).
    const DualMesh dual = build_dual_mesh(m);
    const Permeability unit{std::vector<double>(m.tets.size(), 1.0), std::vector<double>(m.tets.size(), 1.0)};
    const WrongSignEdges ws = count_wrong_sign_edges(m, dual, edge_transmissibility(m, dual, unit));
    r["dual"] = {{"permeability", "isotropic, unit"}, {"edges", ws.edges}, {"wrong_sign_edges", ws.total}};
    r["timings"] = {{"total_s", seconds_since(t0)}};
    if (!out_dir.empty()) {
      OutputDir out(out_dir);
      write_quality_files(out, m, q, std::filesystem::path(mesh_path).filename().string());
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
    for (const auto& rv : q.regions)
      std::cout << fmt::format("  region    {}: {} tets, {:.9g} m^3\n", rv.name, rv.tets, rv.volume);
    std::cout << fmt::format(
        "  CVFEM     {} of {} edges have a wrong-sign coefficient (isotropic K: no M-matrix there)\n",
        ws.total, ws.edges);
    return 0;
  } catch (const InvalidInput& e) {
    return report_invalid(e, mesh_path, "quality");
  }
}

}  // namespace sbrm::app
