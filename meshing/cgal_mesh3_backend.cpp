// CGAL Mesh_3 behind one translation unit (the heaviest CGAL include of the project).
//
// The PLC's triangles are grouped into patches, one per model surface and pair of regions on its
// sides; each patch becomes a polyhedral surface of a CGAL::Polyhedral_complex_mesh_domain_3 with
// its two subdomain indices (region + 1; 0 = outside). Patch borders (where surfaces meet: the
// horizon/fault intersection curves, the box edges, the surface borders) are protected as 1D
// features (detect_features(): borders and sharp edges), so they come out as chains of mesh edges. Mesh_3
// runs in a forked child (meshing/child_process) with a time limit: on thin wedges and nearly conformal
// patches it can run for a very long time.

#include "meshing/cgal_mesh3_backend.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_polyhedron_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polyhedral_complex_mesh_domain_3.h>
#include <CGAL/make_mesh_3.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <new>
#include <unordered_map>

#include "core/error.hpp"
#include "meshing/child_process.hpp"
#include "meshing/face_labels.hpp"

namespace sbrm {

CgalCriteria cgal_criteria(const CgalMeshOptions& o, double h) {
  CgalCriteria c;
  c.facet_size = o.facet_size > 0 ? o.facet_size : h;
  c.cell_size = o.cell_size > 0 ? o.cell_size : h;
  c.facet_distance = o.facet_distance > 0 ? o.facet_distance : h / 20;
  c.edge_size = o.edge_size > 0 ? o.edge_size : c.facet_size;
  c.facet_angle = o.facet_angle;
  c.cell_radius_edge = o.cell_radius_edge;
  return c;
}

bool cgal_parallel_available() {
#ifdef CGAL_LINKED_WITH_TBB
  return true;
#else
  return false;
#endif
}

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Polyhedron = CGAL::Mesh_polyhedron_3<K>::type;
using Domain = CGAL::Polyhedral_complex_mesh_domain_3<K>;
using Clock = std::chrono::steady_clock;

struct Patches {
  std::vector<Polyhedron> polyhedra;
  std::vector<std::pair<int, int>> subdomains;  // (region behind + 1, region in front + 1); 0 = outside
  std::vector<int> surface;                     // model surface of each patch
};

Patches make_patches(const Plc& plc) {
  std::map<std::array<int, 3>, std::vector<Index>> groups;  // (surface, front, back) -> triangles
  for (size_t t = 0; t < plc.triangles.size(); ++t) {
    const auto& r = plc.triangle_regions[t];
    if (r[0] < kOutside || r[1] < kOutside)
      throw MeshingFailed(
          fmt::format("surface '{}' borders space no seed marks; every closed cell needs a seed",
                      plc.surface_name(plc.triangle_surface[t])));
    groups[{plc.triangle_surface[t], r[0], r[1]}].push_back(static_cast<Index>(t));
  }
  Patches p;
  for (const auto& [key, tris] : groups) {
    const int front = key[1] + 1, back = key[2] + 1;  // kOutside (-1) -> 0
    if (front == back) continue;  // a surface inside one region separates nothing Mesh_3 can mesh
    std::vector<K::Point_3> pts;
    std::vector<std::array<std::size_t, 3>> polys;
    std::unordered_map<Index, std::size_t> local;
    for (Index t : tris) {
      std::array<std::size_t, 3> f{};
      for (int k = 0; k < 3; ++k) {
        const Index v = plc.triangles[t][k];
        auto [it, fresh] = local.emplace(v, pts.size());
        if (fresh) pts.emplace_back(plc.points[v].x, plc.points[v].y, plc.points[v].z);
        f[k] = it->second;
      }
      polys.push_back(f);
    }
    const auto before = polys;
    namespace PMP = CGAL::Polygon_mesh_processing;
    PMP::orient_polygon_soup(pts, polys);  // duplicates non-manifold vertices; may flip faces
    // Which way did the faces end up? Compare each face's normal with the PLC triangle's.
    size_t same = 0, flipped = 0;
    for (size_t i = 0; i < polys.size(); ++i) {
      auto pos = [&](std::size_t v) { return pts[v]; };
      const auto n0 = CGAL::normal(pos(before[i][0]), pos(before[i][1]), pos(before[i][2]));
      const auto n1 = CGAL::normal(pos(polys[i][0]), pos(polys[i][1]), pos(polys[i][2]));
      (n0 * n1 > 0 ? same : flipped)++;
    }
    if (same != 0 && flipped != 0)
      throw MeshingFailed(
          fmt::format("the part of surface '{}' between {} and {} is not consistently orientable",
                      plc.surface_name(key[0]), key[1] < 0 ? "outside" : plc.region_names[key[1]],
                      key[2] < 0 ? "outside" : plc.region_names[key[2]]));
    Polyhedron poly;
    PMP::polygon_soup_to_polygon_mesh(pts, polys, poly);
    p.polyhedra.push_back(std::move(poly));
    // CGAL: a point on the negative side of a patch triangle (opposite its normal) lies in
    // pair.first, on the positive side in pair.second (Polyhedral_complex_mesh_domain_3::Is_in_domain).
    p.subdomains.push_back(flipped ? std::pair{front, back} : std::pair{back, front});
    p.surface.push_back(key[0]);
  }
  return p;
}

// In the child: the complex as our TetMesh (regions, positive tets, faces labelled by surface) and
// its counts: patches, restricted facets off the cells' boundary, boundary faces labelled by
// neighbours, boundary faces left unlabelled.
template <class C3t3>
std::pair<TetMesh, std::vector<std::int64_t>> to_tet_mesh(const C3t3& c3t3, const Plc& plc,
                                                          const std::vector<int>& patch_surface,
                                                          std::size_t patches) {
  using Tr = typename C3t3::Triangulation;
  const Tr& tr = c3t3.triangulation();
  TetMesh m;
  std::unordered_map<typename Tr::Vertex_handle, Index, CGAL::Handle_hash_function> id;
  auto index = [&](typename Tr::Vertex_handle v) {
    auto [it, fresh] = id.emplace(v, static_cast<Index>(id.size()));
    if (fresh) {
      const auto q = tr.geom_traits().construct_point_3_object()(tr.point(v));
      m.points.push_back({CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())});
    }
    return it->second;
  };
  const int nr = static_cast<int>(plc.region_names.size());
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    std::array<Index, 4> v{};
    for (int k = 0; k < 4; ++k) v[k] = index(c->vertex(k));
    const int region = static_cast<int>(c3t3.subdomain_index(c)) - 1;
    if (region < 0 || region >= nr)
      throw MeshingFailed(fmt::format("CGAL Mesh_3 returned tet {} in subdomain {}, which is no region",
                                      m.tets.size(), region + 1),
                          FailureKind::BadMesh);
    m.tets.push_back(v);
    m.tet_region.push_back(region);
  }
  for (auto& v : m.tets)
    if (tet_volume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]) < 0) std::swap(v[2], v[3]);
  // The model surfaces in the mesh are the faces between cells of different subdomains (or a cell
  // and the outside): the boundary of the cells, which the volumes and the control volumes see.
  // Mesh_3's restricted facets (facets_in_complex) carry the patch ids, but near sharp features
  // they need not coincide with that boundary (seen: restricted facets overlapping on a box side).
  // So every boundary face takes its restricted facet's surface where it is one, else the surface
  // of a neighbouring boundary face with the same two subdomains (spread_face_labels).
  using Cell = typename Tr::Cell_handle;
  std::vector<std::array<std::int64_t, 3>> faces;
  std::vector<std::array<int, 2>> sides;
  std::vector<int> labels;
  std::int64_t restricted = 0;
  for (auto c = c3t3.cells_in_complex_begin(); c != c3t3.cells_in_complex_end(); ++c) {
    const Cell ch = c;
    const int si = static_cast<int>(c3t3.subdomain_index(ch));
    for (int i = 0; i < 4; ++i) {
      const Cell nb = ch->neighbor(i);
      const int sn = c3t3.is_in_complex(nb) ? static_cast<int>(c3t3.subdomain_index(nb)) : 0;
      if (si == sn || (sn != 0 && !(ch < nb))) continue;  // not a surface, or the other cell lists it
      std::array<std::int64_t, 3> v{};
      for (int k = 1; k <= 3; ++k) v[k - 1] = index(ch->vertex((i + k) & 3));
      int label = kUnlabelled;
      if (const typename C3t3::Facet f(ch, i); c3t3.is_in_complex(f)) {
        const auto patch = static_cast<size_t>(c3t3.surface_patch_index(f));
        if (patch < patch_surface.size()) label = patch_surface[patch];
        ++restricted;
      }
      faces.push_back(v);
      sides.push_back({std::min(si, sn), std::max(si, sn)});
      labels.push_back(label);
    }
  }
  const FaceLabelSpread spread = spread_face_labels(faces, sides, labels);
  for (size_t f = 0; f < faces.size(); ++f) {
    if (labels[f] < 0) continue;
    m.faces.push_back(
        {static_cast<Index>(faces[f][0]), static_cast<Index>(faces[f][1]), static_cast<Index>(faces[f][2])});
    m.face_surface.push_back(labels[f]);
  }
  m.point_well.assign(m.points.size(), kNone);
  const auto in_complex = static_cast<std::int64_t>(c3t3.number_of_facets_in_complex());
  return {std::move(m),
          {static_cast<std::int64_t>(patches), in_complex - restricted, spread.labelled_by_neighbours,
           spread.unlabelled}};
}

template <class Concurrency>
void mesh_and_send(PipeWriter& w, const Plc& plc, const CgalMeshOptions& o, const CgalCriteria& cr) {
  using Tr = typename CGAL::Mesh_triangulation_3<Domain, CGAL::Default, Concurrency>::type;
  using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr, Domain::Corner_index, Domain::Curve_index>;
  using Criteria = CGAL::Mesh_criteria_3<Tr>;
  namespace params = CGAL::parameters;
  const auto t0 = Clock::now();
  CGAL::get_default_random() = CGAL::Random(o.seed);
  CGAL::Random rng(o.seed);
  Patches p = make_patches(plc);
  Domain domain(p.polyhedra.begin(), p.polyhedra.end(), p.subdomains.begin(), p.subdomains.end(), &rng);
  // Sharp edges (dihedral below 120 degrees, e.g. a box corner inside one surface) and every patch
  // border (intersection curves, box edges, surface borders) become protected 1D features.
  domain.detect_features(60);
  // detect_features() renumbers the patches (split at sharp edges): map each new patch id back to
  // its polyhedron, and so to the model surface.
  std::vector<int> patch_surface;
  for (size_t k = 0; k < domain.polyhedra().size(); ++k) {
    const Polyhedron& poly = domain.polyhedra()[k];
    const auto pid = get(CGAL::face_patch_id_t<Domain::Patch_id>(), poly);
    for (auto f : faces(poly)) {
      const auto id = static_cast<size_t>(get(pid, f));
      if (patch_surface.size() <= id) patch_surface.resize(id + 1, -1);
      patch_surface[id] = p.surface[k];
    }
  }
  Criteria criteria(params::edge_size = cr.edge_size, params::facet_angle = cr.facet_angle,
                    params::facet_size = cr.facet_size, params::facet_distance = cr.facet_distance,
                    params::cell_radius_edge_ratio = cr.cell_radius_edge, params::cell_size = cr.cell_size);
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, params::no_perturb(), params::no_exude());
  // The optimisers in CGAL's order, each given what is left of the time limit.
  auto left = [&] {
    return std::max(1.0, o.time_limit_s - std::chrono::duration<double>(Clock::now() - t0).count());
  };
  if (o.odt) CGAL::odt_optimize_mesh_3(c3t3, domain, params::time_limit = left());
  if (o.lloyd) CGAL::lloyd_optimize_mesh_3(c3t3, domain, params::time_limit = left());
  if (o.perturb) CGAL::perturb_mesh_3(c3t3, domain, params::time_limit = left());
  if (o.exude) CGAL::exude_mesh_3(c3t3, params::time_limit = left());

  const auto [mesh, counts] = to_tet_mesh(c3t3, plc, patch_surface, p.polyhedra.size());
  send_mesh(w, mesh, counts);
}

}  // namespace

CgalRun cgal_mesh(const Plc& plc, const CgalMeshOptions& o, double target_edge_length) {
  CgalRun run;
  run.criteria = cgal_criteria(o, target_edge_length);
  const CgalCriteria& cr = run.criteria;
  SBRM_REQUIRE(cr.facet_size > 0 && cr.cell_size > 0 && cr.facet_distance > 0 && cr.edge_size > 0,
               "CGAL Mesh_3 sizes must be positive");
  run.parallel = o.parallel && cgal_parallel_available();
  run.description = fmt::format(
      "edge_size {:g} m, facet_size {:g} m, facet_distance {:g} m, facet_angle {:g} deg, cell_size {:g} m, "
      "cell_radius_edge {:g}; optimisers:{}{}{}{}{}; seed {}; {}",
      cr.edge_size, cr.facet_size, cr.facet_distance, cr.facet_angle, cr.cell_size, cr.cell_radius_edge,
      o.odt ? " odt" : "", o.lloyd ? " lloyd" : "", o.perturb ? " perturb" : "", o.exude ? " exude" : "",
      (o.odt || o.lloyd || o.perturb || o.exude) ? "" : " none", o.seed,
      run.parallel ? "parallel (TBB)" : "sequential");
  const ChildRun child = run_in_child(
      [&](PipeWriter& w) {
        try {
#ifdef CGAL_LINKED_WITH_TBB
          if (run.parallel) {
            mesh_and_send<CGAL::Parallel_tag>(w, plc, o, cr);
            return;
          }
#endif
          mesh_and_send<CGAL::Sequential_tag>(w, plc, o, cr);
        } catch (const MeshingFailed& e) {
          send_failure(w, e.kind(), e.code(), e.what());
        } catch (const std::bad_alloc&) {
          send_failure(w, FailureKind::OutOfMemory, 0, "out of memory");
        } catch (const std::exception& e) {
          send_failure(w, FailureKind::Mesher, 0, e.what());
        }
      },
      o.time_limit_s, "CGAL Mesh_3");
  run.seconds = child.seconds;
  run.peak_rss_mb = child.peak_rss_mb;
  const std::string tail = child.printed.empty() ? "" : fmt::format(" (CGAL printed: \"{}\")", child.printed);
  if (child.timed_out)
    throw MeshingFailed(
        fmt::format("CGAL Mesh_3 did not finish within the time limit of {:g} s ({}); Mesh_3 can run "
                    "very long near thin wedges and on patches that are not exactly conformal: raise "
                    "mesh.cgal.time_limit, coarsen the criteria or raise edge_size",
                    o.time_limit_s, run.description),
        FailureKind::MesherTimeLimit);
  if (child.signal != 0)
    throw MeshingFailed(fmt::format("CGAL Mesh_3 stopped with signal {} ({}) while meshing ({}){}",
                                    child.signal, strsignal(child.signal), run.description, tail),
                        FailureKind::Mesher, 0, child.signal);
  if (child.message.empty())
    throw MeshingFailed(fmt::format("the CGAL Mesh_3 process ended without a result (exit status {}){}",
                                    child.exit_status, tail),
                        FailureKind::Internal);
  MesherReply reply = decode_reply(child.message);
  if (!reply.ok)
    throw MeshingFailed(fmt::format("CGAL Mesh_3 failed: {}{}", reply.message, tail), reply.kind, reply.code);
  SBRM_CHECK(reply.counts.size() == 4, "the CGAL Mesh_3 process sent " << reply.counts.size() << " counts");
  run.patches = static_cast<int>(reply.counts[0]);
  run.restricted_facets_off_boundary = reply.counts[1];
  run.faces_labelled_by_neighbours = reply.counts[2];
  run.faces_unlabelled = reply.counts[3];
  if (reply.mesh.tets.empty())
    throw MeshingFailed(fmt::format("CGAL Mesh_3 returned no tetrahedra ({}): are the seeds' regions closed?",
                                    run.description),
                        FailureKind::BadMesh);
  if (run.faces_unlabelled > 0)
    throw MeshingFailed(
        fmt::format("CGAL Mesh_3 left {} faces between regions that no model surface reaches; "
                    "the mesh does not follow the model's surfaces there",
                    run.faces_unlabelled),
        FailureKind::BadMesh);
  TetMesh& m = run.mesh;
  m = std::move(reply.mesh);
  m.region_names = plc.region_names;
  for (const auto& s : plc.surfaces) m.surface_names.push_back(s.name);
  return run;
}

}  // namespace sbrm
