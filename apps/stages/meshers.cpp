// The mesh stage (wells, mesher, invariants) and the assessment every meshing command shares.

#include "apps/stages/meshers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <future>
#include <limits>

#include "meshing/tetgen_backend.hpp"
#include "meshing/well_snapping.hpp"
#include "solver/dual_mesh.hpp"
#ifdef SBRM_WITH_CGAL_MESH3
#include "meshing/cgal_mesh3_backend.hpp"
#endif

namespace sbrm::app {

const char* to_string(Mesher m) { return m == Mesher::Cgal ? "cgal" : "tetgen"; }
const char* label(Mesher m) { return m == Mesher::Cgal ? "CGAL" : "TetGen"; }

Mesher parse_mesher(std::string_view s) {
  if (s == "tetgen") return Mesher::TetGen;
  if (s == "cgal") return Mesher::Cgal;
  throw InvalidInput(fmt::format("--mesher {}: expected tetgen or cgal", s));
}

bool cgal_mesh3_built() {
#ifdef SBRM_WITH_CGAL_MESH3
  return true;
#else
  return false;
#endif
}

namespace {

MesherRun mesher_run(TetMesh&& mesh, const PlacedWells& wells, Mesher mesher, std::string options,
                     double seconds, double peak_rss_mb) {
  MesherRun r;
  r.mesh = std::move(mesh);
  r.mesh.well_names = wells.names;
  r.mesher = mesher;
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
  TetgenOptions to = m.mesh.tetgen;
  to.max_volume *= max_volume_scale;
  TetgenRun t = tetgen_mesh(plc, extras, to);
  MesherRun r =
      mesher_run(std::move(t.mesh), wells, Mesher::TetGen, "-" + t.switches, t.seconds, t.peak_rss_mb);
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
  MesherRun r = mesher_run(std::move(c.mesh), wells, Mesher::Cgal, "Mesh_3: " + c.description, c.seconds,
                           c.peak_rss_mb);
  r.facet_distance = c.criteria.facet_distance;
  r.restricted_facets_off_boundary = c.restricted_facets_off_boundary;
  r.faces_labelled_by_neighbours = c.faces_labelled_by_neighbours;
  r.parallel = c.parallel;
  // Mesh_3 takes no interior points: each well node goes to the nearest mesh node.
  SnappedWells s = snap_wells_to_nodes(r.mesh, wells);
  r.well_nodes = std::move(s.nodes);
  r.well_snap_m = s.max_distance_m;
  return r;
}
#else
MesherRun run_cgal(const Model&, const Plc&, const PlacedWells&, const CgalMeshOptions*) {
  throw InvalidInput(
      "--mesher cgal: this sbrm was built without CGAL Mesh_3 (configure with -DSBRM_WITH_CGAL_MESH3=ON)");
}
#endif

static void improve_stage(MeshStage& ms, const Model& m, nlohmann::ordered_json& timings,
                          const std::function<void(const MeshStage&)>& while_improving) {
  // TetGen returns the PLC's points, then the well nodes, in their input order, then its own.
  const size_t num_fixed = ms.plc.points.size() + ms.wells.extra_points.size();
  ms.mesher_mesh = ms.run.mesh;
  // The improvement is one thread's work: the other core measures the mesher's own mesh meanwhile
  // (it reads ms.mesher_mesh, ms.plc and ms.wells, which nothing writes until both are done).
  std::future<void> side;
  if (while_improving) side = std::async(std::launch::async, [&] { while_improving(ms); });
  try {
    ms.improve = improve_mesh(ms.run.mesh, std::vector<char>(num_fixed, 1), m.mesh.improve);
  } catch (...) {
    if (side.valid()) side.wait();
    throw;
  }
  if (side.valid()) side.get();
  timings["improve_s"] = ms.improve.seconds;
  const auto t0 = Clock::now();
  const std::vector<std::string> broken = improvement_kept(*ms.mesher_mesh, ms.run.mesh, num_fixed);
  timings["improve_check_s"] = seconds_since(t0);
  if (!broken.empty()) {
    std::string msg =
        "the mesh improvement stage broke the mesh (a bug in sbrm: please report the model; "
        "mesh.improve: false meshes without it):";
    for (const auto& b : broken) msg += "\n  " + b;
    throw MeshingFailed(msg, FailureKind::BadMesh);
  }
  check_invariants(ms.run.mesh);
}

MeshStage mesh_stage(const Model& m, const SurfaceStages& st, Mesher mesher, nlohmann::ordered_json& timings,
                     const std::function<void(const MeshStage&)>& while_improving) {
  MeshStage ms;
  auto t0 = Clock::now();
  // TetGen takes the wells as input: their crossings split the PLC's facets. CGAL meshes the PLC
  // as it is and the wells go to the nearest mesh nodes.
  Plc with_wells = st.plc;
  ms.wells = place_wells(m, with_wells);
  ms.plc = mesher == Mesher::TetGen ? std::move(with_wells) : st.plc;
  timings["wells_s"] = seconds_since(t0);
  ms.run = mesher == Mesher::TetGen ? run_tetgen(m, ms.plc, ms.wells) : run_cgal(m, ms.plc, ms.wells);
  timings["mesher_s"] = ms.run.seconds;
  timings[std::string(to_string(mesher)) + "_s"] = ms.run.seconds;
  check_invariants(ms.run.mesh);
  if (mesher == Mesher::TetGen && m.mesh.improve.enabled) improve_stage(ms, m, timings, while_improving);
  return ms;
}

double Assessment::max_hausdorff() const {
  double w = 0;
  for (const auto& f : fidelity) w = std::max(w, f.symmetric);
  return w;
}

DualFigures dual_figures(const TetMesh& mesh) {
  const DualMesh dual = build_dual_mesh(mesh);
  const Permeability unit{std::vector<double>(mesh.tets.size(), 1.0),
                          std::vector<double>(mesh.tets.size(), 1.0)};
  DualFigures f;
  f.wrong_sign = count_wrong_sign_edges(mesh, dual, edge_transmissibility(mesh, dual, unit));
  std::vector<double> cv;
  for (size_t i = 0; i < dual.cv_volume.size(); ++i)
    if (dual.cv_volume[i] > 0) cv.push_back(dual.cv_volume[i]);  // nodes on no tet have none
  if (cv.empty()) return f;
  const auto mid = cv.begin() + static_cast<std::ptrdiff_t>(cv.size() / 2);
  std::nth_element(cv.begin(), mid, cv.end());
  f.cv_median = *mid;
  f.cv_min = std::numeric_limits<double>::max();
  for (size_t i = 0; i < dual.cv_volume.size(); ++i) {
    const double v = dual.cv_volume[i];
    if (!(v > 0)) continue;
    if (v < f.cv_min) f.cv_min = v, f.cv_min_at = mesh.points[i];
    f.cv_below_median_100 += v < f.cv_median / 100;
  }
  return f;
}

Assessment assess(const MesherRun& run, const Plc& plc, const Model& m, const AssessOptions& what,
                  nlohmann::ordered_json* timings) {
  auto timed = [&](const char* key, auto&& f) {
    const auto t0 = Clock::now();
    f();
    if (timings) (*timings)[key] = seconds_since(t0);
  };
  Assessment a;
  const TetMesh& tm = run.mesh;
  // The dual figures (one thread's work) on the other core while the quality (both cores) and the
  // conformity are measured here.
  std::future<void> dual;
  double dual_s = 0;
  if (what.wrong_sign_edges)
    dual = std::async(std::launch::async, [&] {
      const auto t0 = Clock::now();
      a.dual = dual_figures(tm);
      dual_s = seconds_since(t0);
    });
  struct Join {  // an exception below leaves only after the dual figures' thread is done with `a`
    std::future<void>& f;
    ~Join() {
      if (f.valid()) f.wait();
    }
  } join{dual};
  timed("quality_s", [&] { a.quality = measure_quality(tm); });
  for (const auto& t : a.quality.tets) a.slivers += t.min_dihedral_deg() < 5.0;
  if (what.fidelity) timed("fidelity_s", [&] { a.fidelity = surface_fidelity(plc, tm); });
  timed("conformity_s", [&] {
    a.tolerance = conformity_tolerance(run.facet_distance, norm(m.box.extent()));
    a.conformity = boundary_conformity(plc, tm, a.tolerance.distance_m);
  });
  a.exact_volume = plc.region_volume;
  std::vector<double> mesh_volume;
  for (const auto& rv : a.quality.regions) mesh_volume.push_back(rv.volume);
  a.exactness = mesh_exactness(mesh_volume, a.exact_volume, a.conformity, a.tolerance);
  a.exact_mesher = run.facet_distance == 0;  // CGAL approximates curved surfaces within its facet distance
  if (dual.valid()) {
    dual.get();
    if (timings) (*timings)["dual_s"] = dual_s;
  }
  return a;
}

}  // namespace sbrm::app
