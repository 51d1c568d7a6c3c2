#include "apps/stages/pipeline.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <limits>
#include <utility>

#include "meshing/wells.hpp"

namespace sbrm::app {

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int report_invalid(const InvalidInput& e, const std::string& path, const char* command,
                   const std::string& written) {
  for (const auto& d : e.diagnostics()) std::cerr << "error: " << d.str() << "\n";
  const size_t n = e.diagnostics().size();
  std::cerr << fmt::format("sbrm {}: {} problem{} in {}{}\n", command, n, n == 1 ? "" : "s", path,
                           std::string_view(command) == "check" ? std::string() : "; " + written);
  return 1;
}

std::string box_text(const BBox3& b) {
  return fmt::format("x [{:g}, {:g}] y [{:g}, {:g}] z [{:g}, {:g}] m", b.min.x, b.max.x, b.min.y, b.max.y,
                     b.min.z, b.max.z);
}

void print_model_warnings(const Model& m) {
  for (const auto& w : m.warnings) std::cerr << "warning: " << w.str() << "\n";
}

void print_model_line(const Model& m) {
  std::cout << fmt::format("  model     {}: {} curves, {} patches, {} regions, {} wells; box {}\n",
                           m.name.empty() ? "(unnamed)" : m.name, m.curves.size(), m.patches.size(),
                           m.regions.size(), m.wells.size(), box_text(m.box));
  // The crossings sbrm computed (meshing/intersections.hpp), one line each.
  for (const DerivedIntersection& x : m.intersections)
    std::cout << fmt::format(
        "  crossing  {}: {} from ({:.6g}, {:.6g}, {:.6g}) to ({:.6g}, {:.6g}, {:.6g}), {:.6g} m; {}\n",
        x.curve,
        x.rule == IntersectionRuleKind::Cross
            ? fmt::format("'{}' and '{}' cross", x.surface_a, x.surface_b)
            : fmt::format("'{}' ends at '{}'", x.ends, x.ends == x.surface_a ? x.surface_b : x.surface_a),
        x.from.x, x.from.y, x.from.z, x.to.x, x.to.y, x.to.z, x.length_m,
        x.exact ? "exact" : fmt::format("within {:.2g} m of both surfaces", x.max_distance_m));
}

RegionProperties region_properties(const Model& m) {
  RegionProperties props;
  for (const auto& r : m.regions) {
    props.kh_md.push_back(r.kh_md);
    props.kv_md.push_back(r.kh_md * r.kv_kh);
    props.porosity.push_back(r.porosity);
  }
  return props;
}

// Junction wedges below mesh.min_wedge_angle are PLC problems (thin_wedge), the smallest first.
static void add_thin_wedges(const Model& m, SurfaceStages& st) {
  const double limit = m.mesh.min_wedge_angle;
  size_t listed = 0;
  for (const JunctionWedge& j : st.geometry.junctions) {  // smallest first
    if (!(j.angle_deg < limit)) break;
    ++st.check.num_problems_found;
    if (++listed > 3) continue;  // three listed, the rest counted
    st.check.problems.push_back(
        {PlcProblemKind::ThinWedge,
         fmt::format(
             "surfaces '{}' and '{}' meet along {} near ({:.6g}, {:.6g}, {:.6g}) at a wedge of {:.3g} "
             "degrees (region {}), below mesh.min_wedge_angle {:g} degrees: no mesh there has a "
             "dihedral angle above the wedge's, and TetGen puts tets in the wrong region at such "
             "wedges; expected the surfaces to meet at a wider angle there (or set "
             "mesh.min_wedge_angle lower; 0 accepts any wedge)",
             st.plc.surface_name(j.surface_a), st.plc.surface_name(j.surface_b),
             j.curve_id >= 0 ? fmt::format("curve '{}'", j.curve) : j.curve, j.where.x, j.where.y, j.where.z,
             j.angle_deg,
             j.region >= 0 && static_cast<size_t>(j.region) < st.plc.region_names.size()
                 ? st.plc.region_names[j.region]
                 : "?",
             limit),
         j.where,
         {j.surface_a, j.surface_b}});
  }
}

Model load_model(const std::string& path, nlohmann::ordered_json* timings) {
  Model m = read_model(path);
  const auto t0 = Clock::now();
  m = resolved(std::move(m));
  if (timings) (*timings)["intersections_s"] = seconds_since(t0);
  return m;
}

Model resolved(Model m) { return m.intersections_resolved ? m : resolve_intersections(m); }

SurfaceStages surface_stages(const Model& m, nlohmann::ordered_json& timings) {
  SBRM_CHECK(
      m.intersections_resolved || m.intersection_rules.empty(),
      "internal: the surface stages of a model whose intersection rules are not resolved (load_model)");
  SurfaceStages st;
  auto t0 = Clock::now();
  st.sampling = sample_curves(m);
  timings["sampling_s"] = seconds_since(t0);
  t0 = Clock::now();
  st.surface = build_surface_mesh(m, st.sampling);
  timings["surface_mesh_s"] = seconds_since(t0);
  t0 = Clock::now();
  st.plc = build_plc(m, st.surface);
  timings["plc_s"] = seconds_since(t0);
  // The regions' max_volume options, against the exact region volumes: before any meshing.
  if (auto d = region_tets_over_bound(m, st.plc.region_volume)) throw InvalidInput({*d});
  t0 = Clock::now();
  st.check = check_plc(st.plc, m.mesh.tolerance);
  // Root causes first: the geometric problems (duplicate facets, intersections, ...), then open
  // edges, then the region seeds' problems, which usually follow from the others.
  auto rank = [](PlcProblemKind k) {
    switch (k) {
      case PlcProblemKind::SeedOutside:
      case PlcProblemKind::SeedOnSurface:
      case PlcProblemKind::TwoSeeds:
      case PlcProblemKind::NoSeed:
        return 2;
      case PlcProblemKind::OpenEdge:
        return 1;
      default:
        return 0;
    }
  };
  std::stable_sort(st.check.problems.begin(), st.check.problems.end(),
                   [&](const PlcProblem& a, const PlcProblem& b) { return rank(a.kind) < rank(b.kind); });
  // A well that runs in a surface is the model's problem, said by check, not a mesher crash later.
  if (st.check.ok())
    if (const auto w = find_well_on_surface(m, st.plc)) {
      const SurfaceInfo& s = st.plc.surfaces[w->surface];
      const bool side = s.kind != SurfaceKind::Patch;
      throw InvalidInput(
          {{m.wells[w->well].where, fmt::format("well '{}'", m.wells[w->well].name),
            fmt::format("runs along {} '{}' for {:.4g} m, from {} to {}, within the tolerance "
                        "({:g} m) of it: a well must cross surfaces, not run in them (TetGen "
                        "cannot mesh a well inside a facet, and its nodes there would belong to "
                        "no region); {}",
                        side ? "box side" : "surface", s.name, w->length,
                        fmt::format("({:g}, {:g}, {:g})", w->from.x, w->from.y, w->from.z),
                        fmt::format("({:g}, {:g}, {:g})", w->to.x, w->to.y, w->to.z), m.mesh.tolerance,
                        side ? "move it into the box"
                             : "move it off the surface by more than the tolerance, e.g. half a "
                               "metre into the layer it produces from")}});
    }
  timings["plc_check_s"] = seconds_since(t0);
  t0 = Clock::now();
  std::vector<std::string> curve_names;
  for (const auto& c : m.curves) curve_names.push_back(c.name);
  st.geometry = measure_plc_geometry(st.plc, st.surface.curve_points, curve_names);
  timings["plc_geometry_s"] = seconds_since(t0);
  add_thin_wedges(m, st);
  return st;
}

std::pair<SourceLocation, std::string> plc_problem_location(const Model& m, const SurfaceStages& st,
                                                            const PlcProblem& p) {
  // A seed's problem is the region's: its seed is exactly the problem's point.
  if (p.kind == PlcProblemKind::SeedOutside || p.kind == PlcProblemKind::SeedOnSurface ||
      p.kind == PlcProblemKind::TwoSeeds)
    for (const auto& r : m.regions)
      if (r.seed == p.where) return {r.where, ""};
  for (int s : p.surfaces)
    if (st.plc.surfaces[s].kind == SurfaceKind::Patch)
      return {m.patches[st.plc.surfaces[s].source].where, ""};
  // Only box sides (or nothing) involved: the curve whose samples come nearest to the point.
  Index best = kNone;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < st.sampling.curves.size() && c < m.curves.size(); ++c)
    for (const Vec3& q : st.sampling.curves[c].points)
      if (const double d = distance(q, p.where); d < best_d) {
        best_d = d;
        best = static_cast<Index>(c);
      }
  if (best == kNone) return {{m.file, 1, 1}, ""};
  return {m.curves[best].where,
          fmt::format(" (near curve '{}', {:.3g} m from the point)", m.curves[best].name, best_d)};
}

// PLC problems as errors, located at the first patch involved (its line in the model file).
int report_plc_problems(const Model& m, const SurfaceStages& st, const char* command,
                        const std::string& written) {
  // Seed problems that follow from geometric ones are counted, not listed: they would bury the cause.
  const bool geometric =
      std::any_of(st.check.problems.begin(), st.check.problems.end(), [](const PlcProblem& p) {
        return p.kind != PlcProblemKind::OpenEdge && p.kind != PlcProblemKind::SeedOutside &&
               p.kind != PlcProblemKind::SeedOnSurface && p.kind != PlcProblemKind::TwoSeeds &&
               p.kind != PlcProblemKind::NoSeed;
      });
  size_t suppressed = 0;
  for (const auto& p : st.check.problems) {
    if (geometric && (p.kind == PlcProblemKind::SeedOutside || p.kind == PlcProblemKind::SeedOnSurface ||
                      p.kind == PlcProblemKind::TwoSeeds || p.kind == PlcProblemKind::NoSeed)) {
      ++suppressed;
      continue;
    }
    const auto [where, near] = plc_problem_location(m, st, p);
    std::cerr << "error: "
              << Diagnostic{where, "PLC check (" + to_string(p.kind) + ")", p.message + near}.str() << "\n";
  }
  if (suppressed > 0)
    std::cerr << fmt::format(
        "note: {} more problem{} with the region seeds (closed cells without a seed, or with two) follow{} "
        "from "
        "the problems above and {} not listed: fix those first\n",
        suppressed, suppressed == 1 ? "" : "s", suppressed == 1 ? "s" : "", suppressed == 1 ? "is" : "are");
  std::cerr << fmt::format("sbrm {}: the PLC of {} fails its check: {} problem{}{}\n", command, m.file,
                           st.check.num_problems_found + st.plc.problems.size(),
                           st.check.num_problems_found + st.plc.problems.size() == 1 ? "" : "s",
                           std::string_view(command) == "check" ? std::string() : "; " + written);
  return 1;
}

nlohmann::ordered_json intersections_json(const Model& m) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const DerivedIntersection& x : m.intersections)
    a.push_back({{"surfaces", {x.surface_a, x.surface_b}},
                 {"rule", to_string(x.rule)},
                 {"ends", x.ends.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(x.ends)},
                 {"curve", x.curve},
                 {"length_m", x.length_m},
                 {"from", {{"point", {x.from.x, x.from.y, x.from.z}}, {"on_curves", x.from_on}}},
                 {"to", {{"point", {x.to.x, x.to.y, x.to.z}}, {"on_curves", x.to_on}}},
                 {"max_distance_to_surfaces_m", x.max_distance_m},
                 {"exact", x.exact},
                 {"rule_at", x.where.str()}});
  return a;
}

nlohmann::ordered_json plc_json(const SurfaceStages& st) {
  const Plc& plc = st.plc;
  nlohmann::ordered_json j;
  j["points"] = plc.points.size();
  j["triangles"] = plc.triangles.size();
  j["surface_quads"] = st.surface.quads.size();
  j["surface_triangles"] = st.surface.tris.size();
  j["side_steiner_points"] = st.surface.num_steiner_side_points;
  j["nonmanifold_edges"] = plc.num_nonmanifold_edges;
  j["open_edges"] = plc.num_open_edges;
  j["quad_nonplanarity"] = {{"max", plc.max_quad_nonplanarity}, {"mean", plc.mean_quad_nonplanarity}};
  j["quad_split_rule"] = "shorter diagonal (ties: corners 0-2)";
  auto& surf = j["surfaces"] = nlohmann::ordered_json::array();
  std::vector<size_t> count(plc.surfaces.size(), 0);
  for (int s : plc.triangle_surface) ++count[s];
  for (size_t s = 0; s < plc.surfaces.size(); ++s)
    surf.push_back({{"id", s},
                    {"name", plc.surfaces[s].name},
                    {"kind", plc.surfaces[s].kind == SurfaceKind::Patch ? "patch" : "side"},
                    {"marker", s + 1},
                    {"triangles", count[s]}});
  auto& reg = j["regions"] = nlohmann::ordered_json::array();
  double sum = 0;
  for (size_t r = 0; r < plc.seeds.size(); ++r) {
    reg.push_back({{"id", r},
                   {"name", plc.region_names[r]},
                   {"attribute", r + 1},
                   {"seed", {plc.seeds[r].x, plc.seeds[r].y, plc.seeds[r].z}},
                   {"volume_m3", plc.region_volume[r]}});
    sum += plc.region_volume[r];
  }
  j["enclosed_volume_m3"] = plc.enclosed_volume;
  j["region_volume_sum_m3"] = sum;
  j["cells"] = plc.num_cells;
  auto probs = nlohmann::ordered_json::array();
  for (const auto& p : st.check.problems) {
    probs.push_back({{"kind", to_string(p.kind)},
                     {"message", p.message},
                     {"where", {p.where.x, p.where.y, p.where.z}},
                     {"surfaces", p.surfaces}});
    if (p.gap_m >= 0) probs.back()["gap_m"] = p.gap_m;
  }
  j["check"] = {{"ok", st.check.ok()},
                {"pairs_tested", st.check.pairs_tested},
                {"pairs_tested_fully", st.check.pairs_tested_fully},
                {"phase_s",
                 {{"points", st.check.points_s},
                  {"broad", st.check.broad_s},
                  {"narrow", st.check.narrow_s},
                  {"near_contact", st.check.near_s}}},
                {"problems", probs}};
  return j;
}

void print_plc_lines(const SurfaceStages& st) {
  const Plc& plc = st.plc;
  std::cout << fmt::format(
      "  surface   {} quads on patches, {} triangles on the 4 sides ({} Steiner points inside the sides)\n",
      st.surface.quads.size(), st.surface.tris.size(), st.surface.num_steiner_side_points);
  std::cout << fmt::format(
      "  PLC       {} points, {} triangles, {} junction edges (3+ facets), quad non-planarity max {:.3g}\n",
      plc.points.size(), plc.triangles.size(), plc.num_nonmanifold_edges, plc.max_quad_nonplanarity);
  std::string regions;
  for (size_t r = 0; r < plc.seeds.size(); ++r)
    regions += fmt::format("{}{} {:.6g} m^3", r ? ", " : "", plc.region_names[r], plc.region_volume[r]);
  std::cout << fmt::format("  regions   {}; enclosed {:.9g} m^3\n", regions, plc.enclosed_volume);
  std::cout << fmt::format(
      "  check     {} ({} candidate facet pairs tested exactly)\n",
      st.check.ok() ? "ok: no open edges, no self-intersections, one seed per cell" : "FAILED",
      st.check.pairs_tested);
  print_geometry_line(st);
}

namespace {

nlohmann::ordered_json xyz(const Vec3& p) { return {p.x, p.y, p.z}; }

std::string region_name(const Plc& plc, int r) {
  return r >= 0 && static_cast<size_t>(r) < plc.region_names.size() ? plc.region_names[r] : "";
}

}  // namespace

nlohmann::ordered_json geometry_json(const SurfaceStages& st) {
  const Plc& plc = st.plc;
  const PlcGeometry& g = st.geometry;
  nlohmann::ordered_json j;
  j["junction_edges"] = g.junction_edges;
  nlohmann::ordered_json junctions = nlohmann::ordered_json::array();
  for (const JunctionWedge& w : g.junctions)
    junctions.push_back({{"curve", w.curve},
                         {"edges", w.edges},
                         {"smallest_wedge_deg", w.angle_deg},
                         {"surfaces", {plc.surface_name(w.surface_a), plc.surface_name(w.surface_b)}},
                         {"region", region_name(plc, w.region)},
                         {"where", xyz(w.where)},
                         {"edge", {xyz(w.edge_from), xyz(w.edge_to)}}});
  if (g.junctions.empty()) {
    j["dihedral_bound_deg"] = nullptr;
  } else {
    const JunctionWedge& w = g.junctions.front();
    j["dihedral_bound_deg"] = w.angle_deg;
    j["smallest_wedge"] = junctions.front();
  }
  if (g.has_closest) {
    const FacetGap& c = g.closest;
    j["closest_approach"] = {{"gap_m", c.gap_m},
                             {"surfaces", {plc.surface_name(c.surface_a), plc.surface_name(c.surface_b)}},
                             {"where", xyz(c.where())},
                             {"points", {xyz(c.on_a), xyz(c.on_b)}}};
  } else {
    j["closest_approach"] = nullptr;
  }
  j["junctions"] = junctions;
  j["seconds"] = g.seconds;
  return j;
}

void print_geometry_line(const SurfaceStages& st) {
  const Plc& plc = st.plc;
  const PlcGeometry& g = st.geometry;
  std::string bound = "no junctions";
  if (!g.junctions.empty()) {
    const JunctionWedge& w = g.junctions.front();
    bound = fmt::format(
        "smallest wedge {:.3f} deg ('{}'|'{}' along {} at {}): the bound of any conforming mesh's smallest "
        "dihedral",
        w.angle_deg, plc.surface_name(w.surface_a), plc.surface_name(w.surface_b), w.curve,
        fmt::format("({:.6g}, {:.6g}, {:.6g})", w.where.x, w.where.y, w.where.z));
  }
  std::cout << fmt::format("  geometry  {}\n", bound);
  if (g.has_closest) {
    const FacetGap& c = g.closest;
    const Vec3 p = c.where();
    std::cout << fmt::format(
        "  geometry  closest approach {:.3g} m between '{}' and '{}' at ({:.6g}, {:.6g}, {:.6g})\n", c.gap_m,
        plc.surface_name(c.surface_a), plc.surface_name(c.surface_b), p.x, p.y, p.z);
  }
}

}  // namespace sbrm::app
