#include "apps/cli/commands.hpp"

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/cli/failure.hpp"
#include "apps/report/json.hpp"
#include "apps/report/pictures.hpp"
#include "apps/report/run_page.hpp"
#include "apps/stages/pipeline.hpp"
#include "core/histogram.hpp"
#include "core/io/output_dir.hpp"
#include "core/io/vtu_writer.hpp"
#include "core/io/yaml_reader.hpp"
#include "core/model.hpp"
#include "core/model_writer.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/curved_surface.hpp"
#include "meshing/plc.hpp"
#include "meshing/plc_check.hpp"
#include "meshing/plc_writers.hpp"
#include "meshing/surface_assembly.hpp"

namespace sbrm::app {

int check(const std::string& path, const std::string& out_dir) {
  // With -o, OUT/report.json is written whatever the verdict: a complete report of the check.
  auto write_report = [&](nlohmann::ordered_json& j) {
    if (out_dir.empty()) return;
    // A failed check leaves nothing of an earlier run that looks like the current model's.
    if (j.value("ok", false) != true)
      if (auto moved = move_earlier_results_aside(out_dir); !moved.is_null()) j["previous_results"] = moved;
    OutputDir out(out_dir);
    write_text_file(out.file("report.json"), j.dump(2) + "\n");
    out.commit();
  };
  nlohmann::ordered_json r;
  r["sbrm_version"] = SBRM_VERSION;
  r["command"] = "check";
  r["model"] = {{"file", path}};
  try {
    const Model m = load_model(path);
    print_model_warnings(m);
    r["model"]["name"] = m.name;
    if (!m.warnings.empty()) r["model_warnings"] = problems_json(m.warnings);
    nlohmann::ordered_json timings;
    const SurfaceStages st = surface_stages(m, timings);
    r["valid_model"] = true;
    r["intersections"] = intersections_json(m);
    r["plc"] = plc_json(st);
    r["geometry"] = geometry_json(st);
    r["timings"] = timings;
    r["ok"] = st.check.ok();
    if (!st.check.ok()) {
      report_plc_problems(m, st, "check");
      r["error"] = failure_json(plc_check_failure(m, st));
      write_report(r);
      return 1;
    }
    write_report(r);
    std::cout << "sbrm check " << path << ": ok\n";
    print_model_line(m);
    std::cout << fmt::format("  sampling  {} points on {} curves (target edge length {:g} m)\n",
                             st.sampling.num_points(), m.curves.size(), m.edge_length());
    print_plc_lines(st);
    return 0;
  } catch (const InvalidInput& e) {
    r["valid_model"] = false;
    r["ok"] = false;
    r["model_problems"] = problems_json(e);
    r["error"] = failure_json(failure_of(std::current_exception()));
    write_report(r);
    return report_invalid(e, path, "check");
  }
}

namespace {

// curves.vtu: each curve a chain of line cells (cell field curve_id).
VtuMesh curves_vtu(const Model& m, const CurveSampling& s) {
  VtuMesh cv;
  std::vector<std::int32_t> curve_id, derived;
  for (size_t c = 0; c < m.curves.size(); ++c) {
    const auto base = static_cast<std::int64_t>(cv.points.size());
    const auto& pts = s.curves[c].points;
    cv.points.insert(cv.points.end(), pts.begin(), pts.end());
    // 0: a curve of the model file; 1: an intersection curve sbrm computed; 2: a part of a model
    // curve cut where an intersection curve ends on it.
    const std::string& src = m.curves[c].source;
    const std::int32_t kind = src == "derived:intersection" ? 1 : src == "derived:split" ? 2 : 0;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      cv.add_cell(kVtkLine, {base + static_cast<std::int64_t>(i), base + static_cast<std::int64_t>(i) + 1});
      curve_id.push_back(static_cast<std::int32_t>(c));
      derived.push_back(kind);
    }
  }
  cv.cell_fields.push_back(int_field("curve_id", std::move(curve_id)));
  cv.cell_fields.push_back(int_field("derived", std::move(derived)));
  return cv;
}

// patches.vtu: the Coons grids as quads (cell field patch_id).
VtuMesh patches_vtu(const std::vector<StructuredGrid>& grids, size_t& quads) {
  VtuMesh pv;
  std::vector<std::int32_t> patch_id;
  quads = 0;
  for (size_t p = 0; p < grids.size(); ++p) {
    const StructuredGrid& g = grids[p];
    const auto base = static_cast<std::int64_t>(pv.points.size());
    pv.points.insert(pv.points.end(), g.points.begin(), g.points.end());
    auto id = [&](int i, int j) { return base + i + static_cast<std::int64_t>(g.nu) * j; };
    for (int j = 0; j + 1 < g.nv; ++j)
      for (int i = 0; i + 1 < g.nu; ++i) {
        pv.add_cell(kVtkQuad, {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
        patch_id.push_back(static_cast<std::int32_t>(p));
      }
    quads += g.num_quads();
  }
  pv.cell_fields.push_back(int_field("patch_id", std::move(patch_id)));
  return pv;
}

nlohmann::ordered_json build_report(const std::string& path, const Model& m, const SurfaceStages& st,
                                    const VtuMesh& cv, const VtuMesh& pv, size_t quads,
                                    const nlohmann::ordered_json& timings) {
  const CurveSampling& s = st.sampling;
  const std::vector<StructuredGrid>& grids = st.surface.patch_grids;
  nlohmann::ordered_json r;
  r["sbrm_version"] = SBRM_VERSION;
  r["command"] = "build";
  r["model"] = {{"file", path}, {"name", m.name}};
  r["ok"] = true;
  r["box"] = {{"x", {m.box.min.x, m.box.max.x}},
              {"y", {m.box.min.y, m.box.max.y}},
              {"z", {m.box.min.z, m.box.max.z}}};
  r["counts"] = {{"curves", m.curves.size()},        {"patches", m.patches.size()},
                 {"regions", m.regions.size()},      {"wells", m.wells.size()},
                 {"curve_points", cv.points.size()}, {"curve_segments", cv.num_cells()},
                 {"patch_points", pv.points.size()}, {"patch_quads", quads}};
  r["mesh_options"] = {
      {"target_edge_length_m", m.edge_length()},
      {"tolerance_m", m.mesh.tolerance},
      {"curve_sampling", m.mesh.sampling == CurveSamplingRule::ArcLength ? "arc_length" : "parameter"}};
  auto& jc = r["curves"] = nlohmann::ordered_json::array();
  for (size_t c = 0; c < m.curves.size(); ++c) {
    const auto& cd = m.curves[c];
    jc.push_back({{"id", c},
                  {"name", cd.name},
                  {"degree", cd.curve.degree()},
                  {"control_points", cd.curve.num_control_points()},
                  {"rational", cd.curve.is_rational()},
                  {"source", cd.source},
                  {"length_m", cd.curve.length()},
                  {"samples", s.curves[c].points.size()}});
  }
  auto& jp = r["patches"] = nlohmann::ordered_json::array();
  for (size_t p = 0; p < m.patches.size(); ++p) {
    const auto& pd = m.patches[p];
    nlohmann::ordered_json names = nlohmann::ordered_json::array(), rev = nlohmann::ordered_json::array();
    for (int e = 0; e < 4; ++e) {
      names.push_back(m.curves[pd.curves[e]].name);
      rev.push_back(pd.patch.reversed(e));
    }
    jp.push_back({{"id", p},
                  {"name", pd.name},
                  {"role", to_string(pd.role)},
                  {"curves", names},
                  {"reversed", rev},
                  {"grid", {grids[p].nu, grids[p].nv}},
                  {"quads", grids[p].num_quads()},
                  {"max_corner_gap_m", pd.patch.orientation().max_gap()}});
  }
  r["intersections"] = intersections_json(m);
  r["plc"] = plc_json(st);
  r["geometry"] = geometry_json(st);
  r["timings"] = timings;
  r["files"] = {"curves.vtu",   "patches.vtu", "surface.vtu", "model.poly",
                "surfaces.svg", "index.html",  "report.json"};
  return r;
}

void print_build_summary(const std::string& path, const std::string& out_dir, const Model& m,
                         const SurfaceStages& st, const VtuMesh& cv, const VtuMesh& pv, size_t quads,
                         Clock::time_point t_start) {
  const std::vector<StructuredGrid>& grids = st.surface.patch_grids;
  std::cout << "sbrm build " << path << " -> " << out_dir << "\n";
  print_model_line(m);
  std::cout << fmt::format(
      "  curves    {} sample points, {} segments (target edge length {:g} m, {})\n", cv.points.size(),
      cv.num_cells(), m.edge_length(),
      m.mesh.sampling == CurveSamplingRule::ArcLength ? "along arc length" : "uniform in parameter");
  std::string grid_list;
  for (size_t p = 0; p < grids.size(); ++p)
    grid_list += fmt::format("{}{} {}x{}", p ? ", " : "", m.patches[p].name, grids[p].nu, grids[p].nv);
  std::cout << fmt::format("  patches   {} quads on {} grid points: {}\n", quads, pv.points.size(),
                           grid_list);
  print_plc_lines(st);
  std::cout << fmt::format(
      "  wrote     {}/curves.vtu, patches.vtu, surface.vtu, model.poly, surfaces.svg, report.json; the page "
      "{}/index.html\n",
      out_dir, out_dir);
  std::cout << fmt::format("  time      {:.3f} s\n", seconds_since(t_start));
}

}  // namespace

int build(const std::string& path, const std::string& out_dir, const std::string& section_text,
          const std::string& write_model) {
  return run_command("build", path, out_dir, [&] {
    const auto t_start = Clock::now();
    nlohmann::ordered_json timings;
    const auto t_parse = Clock::now();
    const Model m = load_model(path, &timings);
    print_model_warnings(m);
    const SectionPlane section = parse_section(section_text, m);
    timings["parse_s"] = seconds_since(t_parse);
    const SurfaceStages st = surface_stages(m, timings);
    if (!st.check.ok()) return fail_plc_check(m, st, "build", out_dir);
    if (!write_model.empty()) {
      // The file the user named, written whole then renamed (never half a model), never the model itself.
      std::error_code same;
      if (std::filesystem::equivalent(path, write_model, same))
        throw InvalidInput("--write-model '" + write_model +
                           "' is the model file itself; expected another file");
      const std::string tmp = write_model + ".sbrm-tmp";
      write_text_file(tmp, resolved_model_yaml(m, read_input_file(path, "model file (YAML or JSON)")));
      std::error_code ec;
      std::filesystem::rename(tmp, write_model, ec);
      if (ec) throw OutputError("cannot write '" + write_model + "': " + ec.message());
      std::cout << fmt::format("sbrm build: the model with its {} crossing(s) resolved: {}\n",
                               m.intersections.size(), write_model);
    }

    const auto t_write = Clock::now();
    OutputDir out(out_dir);
    const VtuMesh cv = curves_vtu(m, st.sampling);
    write_vtu(out.file("curves.vtu"), cv);
    size_t quads = 0;
    const VtuMesh pv = patches_vtu(st.surface.patch_grids, quads);  // the grids build_surface_mesh made
    write_vtu(out.file("patches.vtu"), pv);
    write_surface_vtu(out.file("surface.vtu"), st.surface, st.plc);
    write_poly(out.file("model.poly"), st.plc);
    const std::vector<PagePicture> pictures{
        {"the model's surfaces, coloured by surface (paper figure 6); the section's outline dashed",
         "surfaces.svg", surfaces_svg(m, st.plc, section)}};
    write_text_file(out.file("surfaces.svg"), pictures[0].svg);
    timings["write_s"] = seconds_since(t_write);
    timings["total_s"] = seconds_since(t_start);
    const nlohmann::ordered_json r = build_report(path, m, st, cv, pv, quads, timings);
    const std::string summary =
        captured_stdout([&] { print_build_summary(path, out_dir, m, st, cv, pv, quads, t_start); });
    write_text_file(out.file("index.html"), run_page(r, summary, pictures,
                                                     {"curves.vtu", "model.poly", "patches.vtu",
                                                      "report.json", "surface.vtu", "surfaces.svg"}));
    write_text_file(out.file("report.json"), r.dump(2) + "\n");
    out.commit();
    std::cout << summary;
    return 0;
  });
}

namespace {

const PatchDef& find_patch(const Model& m, const std::string& path, const std::string& patch_name) {
  std::string list;
  for (const auto& p : m.patches) {
    if (p.name == patch_name) return p;
    list += (list.empty() ? "" : ", ") + p.name;
  }
  throw InvalidInput({{{path, 0, 0},
                       fmt::format("patch '{}'", patch_name),
                       fmt::format("no such patch; expected one of: {}", list)}});
}

// One of appendix A's two meshes of the patch: written as surface_NAME.vtu, its aspect ratios
// as a histogram series; returns the report's entry for it.
nlohmann::ordered_json mesh_one_way(OutputDir& out, const PatchDef& pd, SurfaceCoordinates coords,
                                    const char* name, const CurvedSurfaceOptions& o,
                                    const std::vector<double>& edges, std::vector<HistogramSeries>& series) {
  const CurvedSurfaceMesh sm = mesh_curved_patch(pd.patch, coords, o);
  std::vector<double> ar;
  for (const auto& t : sm.triangles)
    ar.push_back(triangle_aspect_ratio(sm.points[t[0]], sm.points[t[1]], sm.points[t[2]]));
  VtuMesh v;
  v.points = sm.points;
  std::vector<double> c2;
  for (const auto& c : sm.coords) c2.insert(c2.end(), {c[0], c[1], 0.0});
  for (const auto& t : sm.triangles) v.add_cell(kVtkTriangle, {t[0], t[1], t[2]});
  v.cell_fields.push_back(real_field("aspect_ratio", ar));
  v.point_fields.push_back(real_field("coords_2d", c2, 3));
  write_vtu(out.file(fmt::format("surface_{}.vtu", name)), v);
  const size_t below2 = std::count_if(ar.begin(), ar.end(), [](double a) { return a < 2.0; });
  double sum = 0, mx = 0;
  for (double a : ar) {
    sum += a;
    mx = std::max(mx, a);
  }
  Histogram h = make_histogram(ar, edges);
  nlohmann::ordered_json j = {
      {"points", sm.points.size()},
      {"triangles", sm.triangles.size()},
      {"fraction_below_2", ar.empty() ? 0.0 : static_cast<double>(below2) / ar.size()},
      {"aspect_ratio_max", mx},
      {"aspect_ratio_mean", ar.empty() ? 0.0 : sum / ar.size()},
      {"histogram", {{"edges", h.edges}, {"counts", h.counts}}}};
  series.push_back({name, std::move(h)});
  return j;
}

}  // namespace

int surface(const std::string& path, const std::string& patch_name, const std::string& out_dir, int gu,
            int gv) {
  return run_command("surface", path, out_dir, [&] {
    const auto t_start = Clock::now();
    const Model m = load_model(path);
    print_model_warnings(m);
    const PatchDef& pd = find_patch(m, path, patch_name);
    CurvedSurfaceOptions o;
    if (gu > 0) {
      o.grid_u = gu;
      o.grid_v = gv;
    } else if (pd.grid) {
      o.grid_u = (*pd.grid)[0];
      o.grid_v = (*pd.grid)[1];
    }
    if (o.grid_u < 2 || o.grid_v < 2) throw InvalidInput("--grid needs at least 2 x 2 points");
    OutputDir out(out_dir);
    nlohmann::ordered_json r;
    r["sbrm_version"] = SBRM_VERSION;
    r["command"] = "surface";
    r["model"] = {{"file", path}, {"name", m.name}, {"patch", patch_name}};
    r["ok"] = true;
    r["grid"] = {o.grid_u, o.grid_v};
    r["min_angle_deg"] = o.min_angle_deg;
    r["aspect_ratio_definition"] = "circumradius / (2 inradius) = abc / (8 (s-a)(s-b)(s-c)); 1 = equilateral";
    const std::vector<double> edges = linear_edges(1.0, 5.0, 40);
    std::vector<HistogramSeries> series;
    r["parametric"] = mesh_one_way(out, pd, SurfaceCoordinates::Parametric, "parametric", o, edges, series);
    r["distance"] = mesh_one_way(out, pd, SurfaceCoordinates::Distance, "distance", o, edges, series);
    std::string csv = "bin_lo,bin_hi,parametric,distance\n";
    for (size_t b = 0; b + 1 < edges.size(); ++b)
      csv += fmt::format("{:g},{:g},{},{}\n", edges[b], edges[b + 1], series[0].h.counts[b],
                         series[1].h.counts[b]);
    write_text_file(out.file("aspect_ratio.csv"), csv);
    write_text_file(
        out.file("aspect_ratio.json"),
        nlohmann::ordered_json{{"parametric", r["parametric"]}, {"distance", r["distance"]}}.dump(2) + "\n");
    write_histogram_svg(
        out.file("aspect_ratio.svg"),
        fmt::format("Triangle aspect ratio on patch {} ({}x{} grid)", patch_name, o.grid_u, o.grid_v),
        "aspect ratio (circumradius / 2 inradius)", series);
    r["timings"] = {{"total_s", seconds_since(t_start)}};
    r["files"] = {"surface_parametric.vtu", "surface_distance.vtu", "aspect_ratio.csv",
                  "aspect_ratio.json",      "aspect_ratio.svg",     "report.json"};
    write_text_file(out.file("report.json"), r.dump(2) + "\n");
    out.commit();
    std::cout << "sbrm surface " << path << " --patch " << patch_name << " -> " << out_dir << "\n";
    for (const char* k : {"parametric", "distance"})
      std::cout << fmt::format("  {:<10} {} triangles, {:.1f}% with aspect ratio below 2, max {:.3g}\n", k,
                               r[k]["triangles"].get<size_t>(), 100 * r[k]["fraction_below_2"].get<double>(),
                               r[k]["aspect_ratio_max"].get<double>());
    std::cout << fmt::format(
        "  wrote      {}/surface_parametric.vtu, surface_distance.vtu, aspect_ratio.csv/.json/.svg, "
        "report.json\n",
        out_dir);
    return 0;
  });
}

}  // namespace sbrm::app
