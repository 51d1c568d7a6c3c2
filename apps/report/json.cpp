// The report.json pieces, in one place.

#include "apps/report/json.hpp"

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

nlohmann::ordered_json mesh_json(const MesherRun& run, const Assessment& a, const Model& m,
                                 const PlacedWells& wells) {
  nlohmann::ordered_json regions = nlohmann::ordered_json::array();
  for (const auto& rv : a.quality.regions) {
    const double exact = a.exact_volume[rv.id];
    const double rel = exact > 0 ? std::abs(rv.volume - exact) / exact : 0.0;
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
                  {"model", m.wells[w].model == WellModelKind::Dirichlet ? "dirichlet" : "peaceman"},
                  {"pressure_bar", m.wells[w].pressure_bar},
                  {"rate_m3_per_day", m.wells[w].rate_m3_day},
                  {"nodes", run.well_nodes[w].size()},
                  {"max_node_spacing_m", gap},
                  {"spacing_m", m.well_spacing()}});
  }
  return {{"mesher", to_string(run.mesher)},
          {"options", run.options},
          {"nodes", run.mesh.points.size()},
          {"tets", run.mesh.tets.size()},
          {"faces", run.mesh.faces.size()},
          {"regions", regions},
          {"max_volume_rel_error", a.exactness.worst_volume_rel_error},
          {"slivers_below_5deg", a.slivers},
          {"wells", jw},
          {"well_crossings", run.mesher == Mesher::TetGen ? wells.crossings : 0},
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

nlohmann::ordered_json conformity_json(const Assessment& a, bool per_surface) {
  nlohmann::ordered_json j = {{"ok", a.conformity.ok(a.tolerance.area_rel)},
                              {"tolerance_m", a.tolerance.distance_m},
                              {"area_rel_tolerance", a.tolerance.area_rel},
                              {"max_area_rel_error", a.conformity.max_area_rel_error}};
  if (per_surface) {
    nlohmann::ordered_json cs = nlohmann::ordered_json::array();
    for (const auto& s : a.conformity.surfaces)
      cs.push_back({{"name", s.name},
                    {"plc_area_m2", s.plc_area},
                    {"mesh_area_m2", s.mesh_area},
                    {"faces", s.faces},
                    {"faces_off_surface", s.faces_off_surface},
                    {"facets_uncovered", s.facets_uncovered}});
    j["surfaces"] = cs;
  }
  return j;
}

nlohmann::ordered_json exactness_json(const Assessment& a) {
  const MeshExactness& e = a.exactness;
  return {{"definition",
           "the mesh reproduces its PLC: every region volume equals the exact PLC volume within "
           "region_volume_tolerance (relative) and the faces cover every facet (conformity); a verdict "
           "for meshers that keep the PLC (TetGen), a figure for those that approximate it (CGAL)"},
          {"exact_mesher", a.exact_mesher},
          {"ok", e.ok()},
          {"code", e.failure_code()},
          {"worst_volume_rel_error", e.worst_volume_rel_error},
          {"worst_region", e.worst_region >= 0 ? a.quality.regions[e.worst_region].name : ""},
          {"region_volume_tolerance", kRegionVolumeTolerance},
          {"conformity_ok", e.conformity_ok}};
}

nlohmann::ordered_json dual_json(const DualFigures& d) {
  return {{"permeability", "isotropic, unit"},
          {"edges", d.wrong_sign.edges},
          {"wrong_sign_edges", d.wrong_sign.total},
          {"wrong_sign_fraction", d.wrong_sign.edges ? static_cast<double>(d.wrong_sign.total) /
                                                           static_cast<double>(d.wrong_sign.edges)
                                                     : 0.0},
          {"control_volume_min_m3", d.cv_min},
          {"control_volume_median_m3", d.cv_median},
          {"control_volume_min_over_median", d.cv_median > 0 ? d.cv_min / d.cv_median : 0.0},
          {"control_volume_min_at", {d.cv_min_at.x, d.cv_min_at.y, d.cv_min_at.z}},
          {"control_volumes_below_median_over_100", d.cv_below_median_100}};
}

}  // namespace sbrm::app
