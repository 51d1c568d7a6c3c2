// CGAL 5.5's Tetrahedral_remeshing on a TetGen mesh, beside sbrm's improvement stage (issue 13,
// item 2's evaluation; a benchmark, not a test, built with -DSBRM_BUILD_CGAL_REMESH_BENCH=ON).
//
// usage: sbrm_cgal_remesh_bench MESH [TARGET_EDGE_M] [ITERATIONS]
//   MESH: a mesh sbrm writes (mesh.vtu, or TetGen mesh.node/.ele/.face of `sbrm mesh` with
//   mesh.improve: false). The mesh goes into a Remeshing_triangulation_3 (tet_soup_to_c3t3's
//   build_triangulation, subdomain = region + 1, the surface faces as border facets) and
//   tetrahedral_isotropic_remeshing runs with remesh_boundaries(false): the faces between regions
//   and on the outer boundary stay as they are (so do the junction curves, which lie in them).
//   Well nodes inside a region are not protected. TARGET_EDGE_M defaults to the mesh's median edge
//   length (CGAL 5.5 has a uniform target only: "@todo implement non-uniform sizing field").
// Prints the same figures as report.json for the mesh before and after, and the time.

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_3/tet_soup_to_c3t3.h>
#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>
#include <CGAL/tetrahedral_remeshing.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <map>

#include "core/io/tet_mesh_readers.hpp"
#include "core/quality.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Tr = CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K>;

void print(const char* label, const sbrm::TetMesh& m, double seconds) {
  const sbrm::MeshQuality q = sbrm::measure_quality(m);
  size_t slivers = 0;
  for (const auto& t : q.tets) slivers += t.min_dihedral_deg() < 5.0;
  const sbrm::DualMesh dual = sbrm::build_dual_mesh(m);
  const sbrm::Permeability unit{std::vector<double>(m.tets.size(), 1.0),
                                std::vector<double>(m.tets.size(), 1.0)};
  const sbrm::WrongSignEdges ws =
      sbrm::count_wrong_sign_edges(m, dual, sbrm::edge_transmissibility(m, dual, unit));
  std::vector<double> cv(dual.cv_volume.begin(), dual.cv_volume.end());
  std::erase_if(cv, [](double v) { return !(v > 0); });
  std::nth_element(cv.begin(), cv.begin() + static_cast<std::ptrdiff_t>(cv.size() / 2), cv.end());
  const double median = cv[cv.size() / 2], smallest = *std::min_element(cv.begin(), cv.end());
  fmt::print("| {} | {} | {:.2f}% | {:.3g} | {:.2f} | {} | {:.1f}% | 1/{:.0f} | {:.2f} |\n", label,
             m.tets.size(), 100 * q.fraction_aspect_above_6, q.aspect_max, q.dihedral_min, slivers,
             100.0 * static_cast<double>(ws.total) / static_cast<double>(ws.edges), median / smallest,
             seconds);
  for (const auto& r : q.regions) fmt::print("  region {}: {:.12g} m^3\n", r.name, r.volume);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: {} MESH [TARGET_EDGE_M] [ITERATIONS]\n", argv[0]);
    return 2;
  }
  const sbrm::TetMesh in = sbrm::read_tet_mesh(argv[1]);
  std::vector<double> lengths;
  for (const auto& t : in.tets)
    for (const auto& e : sbrm::kTetEdges)
      lengths.push_back(sbrm::distance(in.points[t[e[0]]], in.points[t[e[1]]]));
  std::nth_element(lengths.begin(), lengths.begin() + static_cast<std::ptrdiff_t>(lengths.size() / 2),
                   lengths.end());
  const double target = argc > 2 ? std::stod(argv[2]) : lengths[lengths.size() / 2];
  const int iterations = argc > 3 ? std::stoi(argv[3]) : 1;

  std::vector<Tr::Point> points;
  for (const auto& p : in.points) points.emplace_back(p.x, p.y, p.z);
  std::vector<std::array<int, 5>> cells;
  for (size_t t = 0; t < in.tets.size(); ++t) {
    const auto& k = in.tets[t];
    cells.push_back({k[0], k[1], k[2], k[3], in.tet_region[t] + 1});  // subdomain 0: outside
  }
  std::map<std::array<int, 3>, Tr::Cell::Surface_patch_index> border;
  for (size_t f = 0; f < in.faces.size(); ++f) {
    // Keyed as build_triangulation looks them up: smallest index first, in either orientation.
    const auto& g = in.faces[f];
    for (const std::array<int, 3>& o :
         {std::array<int, 3>{g[0], g[1], g[2]}, std::array<int, 3>{g[0], g[2], g[1]}}) {
      std::array<int, 3> key = o;
      while (key[0] != std::min({o[0], o[1], o[2]})) std::rotate(key.begin(), key.begin() + 1, key.end());
      border[key] = in.face_surface[f] + 1;
    }
  }
  Tr tr;
  std::vector<Tr::Vertex_handle> handles;
  if (!CGAL::build_triangulation<Tr, true>(tr, points, cells, border, handles)) {
    fmt::print(stderr, "build_triangulation failed\n");
    return 1;
  }
  fmt::print(
      "CGAL tetrahedral_isotropic_remeshing, target edge {:.4g} m, {} iteration(s), "
      "remesh_boundaries(false)\n\n",
      target, iterations);
  fmt::print(
      "| mesh | tets | aspect > 6 | aspect max | min dihedral [deg] | tets < 5 deg | wrong-sign (isotropic) "
      "| "
      "smallest CV / median | seconds |\n|---|---|---|---|---|---|---|---|---|\n");
  print("input", in, 0);
  const auto t0 = std::chrono::steady_clock::now();
  CGAL::tetrahedral_isotropic_remeshing(
      tr, target,
      CGAL::parameters::remesh_boundaries(false).number_of_iterations(static_cast<std::size_t>(iterations)));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  sbrm::TetMesh out;
  out.region_names = in.region_names;
  std::map<Tr::Vertex_handle, sbrm::Index> id;
  for (auto v = tr.finite_vertices_begin(); v != tr.finite_vertices_end(); ++v) {
    id[v] = static_cast<sbrm::Index>(out.points.size());
    out.points.push_back({v->point().x(), v->point().y(), v->point().z()});
  }
  out.point_well.assign(out.points.size(), sbrm::kNone);
  for (auto c = tr.finite_cells_begin(); c != tr.finite_cells_end(); ++c) {
    if (c->subdomain_index() <= 0) continue;
    out.tets.push_back({id[c->vertex(0)], id[c->vertex(1)], id[c->vertex(2)], id[c->vertex(3)]});
    out.tet_region.push_back(c->subdomain_index() - 1);
  }
  print("CGAL remeshed", out, seconds);
  return 0;
}
