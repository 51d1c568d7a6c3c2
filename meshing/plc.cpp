#include "meshing/plc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numeric>
#include <set>
#include <string>

#include "core/union_find.hpp"

namespace sbrm {

namespace {

std::string fmt_point(const Vec3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x, p.y, p.z); }

// The triangle a vertical ray from s meets nearest to s (kNone if none), its distance |z - s.z|
// and the height z where it meets it. Vertical triangles are never met.
struct RayHit {
  Index tri = kNone;
  double distance = INFINITY;
  double z = 0;
};
RayHit vertical_ray(const std::vector<Vec3>& P, const std::vector<std::array<Index, 3>>& tris,
                    const Vec3& s) {
  RayHit h;
  for (size_t t = 0; t < tris.size(); ++t) {
    const auto& v = tris[t];
    const Vec3 &a = P[v[0]], &b = P[v[1]], &c = P[v[2]];
    const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (det == 0) continue;
    const double l1 = ((s.x - a.x) * (c.y - a.y) - (c.x - a.x) * (s.y - a.y)) / det;
    const double l2 = ((b.x - a.x) * (s.y - a.y) - (s.x - a.x) * (b.y - a.y)) / det;
    if (l1 < 0 || l2 < 0 || l1 + l2 > 1) continue;
    const double z = a.z + l1 * (b.z - a.z) + l2 * (c.z - a.z);
    if (std::abs(z - s.z) < h.distance) h = {static_cast<Index>(t), std::abs(z - s.z), z};
  }
  return h;
}

}  // namespace

std::string to_string(PlcProblemKind kind) {
  switch (kind) {
    case PlcProblemKind::OpenEdge:
      return "open_edge";
    case PlcProblemKind::SeedOutside:
      return "seed_outside";
    case PlcProblemKind::SeedOnSurface:
      return "seed_on_surface";
    case PlcProblemKind::TwoSeeds:
      return "two_seeds";
    case PlcProblemKind::NoSeed:
      return "no_seed";
    case PlcProblemKind::DuplicatePoints:
      return "duplicate_points";
    case PlcProblemKind::DegenerateFacet:
      return "degenerate_facet";
    case PlcProblemKind::DuplicateFacet:
      return "duplicate_facet";
    case PlcProblemKind::Overlap:
      return "overlap";
    case PlcProblemKind::TJunction:
      return "t_junction";
    case PlcProblemKind::Intersection:
      return "intersection";
  }
  return "unknown";  // not reached: every kind is listed above (-Wswitch)
}

double quad_nonplanarity(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 d1 = c - a, d2 = d - b;
  Vec3 n = cross(d1, d2);
  const double ln = norm(n);
  const double diag = std::max(norm(d1), norm(d2));
  if (ln == 0 || diag == 0) return 0;
  n = n / ln;
  const Vec3 centroid = 0.25 * (a + b + c + d);
  return std::abs(dot(a - centroid, n)) / diag;
}

Plc build_plc(const Model& m, const SurfaceMesh& sm) {
  Plc plc;
  plc.points = sm.points;
  plc.surfaces = sm.surfaces;
  const auto& P = plc.points;

  // Quads: two triangles along the shorter diagonal (ties: the 0-2 diagonal).
  double sum_np = 0;
  for (size_t q = 0; q < sm.quads.size(); ++q) {
    const auto& v = sm.quads[q];
    const double np = quad_nonplanarity(P[v[0]], P[v[1]], P[v[2]], P[v[3]]);
    plc.max_quad_nonplanarity = std::max(plc.max_quad_nonplanarity, np);
    sum_np += np;
    const bool d02 = distance(P[v[0]], P[v[2]]) <= distance(P[v[1]], P[v[3]]);
    const std::array<std::array<Index, 3>, 2> t =
        d02 ? std::array<std::array<Index, 3>, 2>{{{v[0], v[1], v[2]}, {v[0], v[2], v[3]}}}
            : std::array<std::array<Index, 3>, 2>{{{v[0], v[1], v[3]}, {v[1], v[2], v[3]}}};
    for (const auto& tri : t) {
      plc.triangles.push_back(tri);
      plc.triangle_surface.push_back(sm.quad_surface[q]);
      plc.triangle_facet.push_back(static_cast<Index>(q));
    }
  }
  plc.mean_quad_nonplanarity = sm.quads.empty() ? 0 : sum_np / sm.quads.size();
  for (size_t t = 0; t < sm.tris.size(); ++t) {
    plc.triangles.push_back(sm.tris[t]);
    plc.triangle_surface.push_back(sm.tri_surface[t]);
    plc.triangle_facet.push_back(static_cast<Index>(sm.quads.size() + t));
  }
  for (const auto& r : m.regions) {
    plc.seeds.push_back(r.seed);
    plc.region_names.push_back(r.name);
  }

  const size_t nt = plc.triangles.size();
  std::vector<Vec3> normal(nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& v = plc.triangles[t];
    normal[t] = cross(P[v[1]] - P[v[0]], P[v[2]] - P[v[0]]);
  }

  // Edges and their incident triangles (sorted by edge key).
  struct EdgeUse {
    Index a, b;  // a < b
    Index tri;
    Index opposite;
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& v = plc.triangles[t];
    for (int k = 0; k < 3; ++k) {
      Index a = v[k], b = v[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      uses.push_back({a, b, static_cast<Index>(t), v[(k + 2) % 3]});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.tri < y.tri);
  });

  // Sides of triangles: 2t = the side the normal points to, 2t+1 the other. Around every edge the
  // triangles are ordered by angle; the space between two consecutive ones joins their facing sides.
  UnionFind uf(2 * nt);
  std::set<int> open_edge_surfaces;
  size_t reported_open = 0;
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].a == uses[i].a && uses[j].b == uses[i].b) ++j;
    const size_t k = j - i;
    const Vec3 pa = P[uses[i].a], pb = P[uses[i].b];
    if (k == 1) {
      ++plc.num_open_edges;
      const int s = plc.triangle_surface[uses[i].tri];
      if (reported_open < 20) {
        plc.problems.push_back({PlcProblemKind::OpenEdge,
                                fmt::format("open edge from {} to {} on surface '{}': a hole in the boundary "
                                            "(expected every edge shared by at least two facets)",
                                            fmt_point(pa), fmt_point(pb), sm.surfaces[s].name),
                                0.5 * (pa + pb),
                                {s}});
      }
      ++reported_open;
    } else {
      if (k > 2) ++plc.num_nonmanifold_edges;
      const Vec3 d = (pb - pa) / norm(pb - pa);
      // Frame perpendicular to the edge.
      Vec3 e1 = std::abs(d.x) < 0.9 ? cross(d, Vec3{1, 0, 0}) : cross(d, Vec3{0, 1, 0});
      e1 = e1 / norm(e1);
      const Vec3 e2 = cross(d, e1);
      struct Around {
        double angle;
        Index tri;
        Vec3 w;
      };
      std::vector<Around> around;
      for (size_t u = i; u < j; ++u) {
        const Vec3 r = P[uses[u].opposite] - pa;
        const Vec3 w = r - dot(r, d) * d;
        around.push_back({std::atan2(dot(w, e2), dot(w, e1)), uses[u].tri, w});
      }
      std::sort(around.begin(), around.end(),
                [](const Around& x, const Around& y) { return x.angle < y.angle; });
      for (size_t u = 0; u < around.size(); ++u) {
        const Around& lo = around[u];
        const Around& hi = around[(u + 1) % around.size()];
        // The wedge from lo (counter-clockwise about d) to hi: lo's side facing +rotation, hi's
        // side facing -rotation.
        const bool lo_plus = dot(normal[lo.tri], cross(d, lo.w)) > 0;
        const bool hi_plus = dot(normal[hi.tri], cross(d, hi.w)) < 0;
        uf.unite(2 * lo.tri + (lo_plus ? 0 : 1), 2 * hi.tri + (hi_plus ? 0 : 1));
      }
    }
    i = j;
  }
  if (reported_open > 20)
    plc.problems.push_back(
        {PlcProblemKind::OpenEdge, fmt::format("... and {} more open edges", reported_open - 20), {}, {}});

  // The outside: the outward sides of the box sides' triangles.
  std::set<Index> outside;
  for (size_t t = 0; t < nt; ++t)
    if (sm.surfaces[plc.triangle_surface[t]].kind == SurfaceKind::Side)
      outside.insert(uf.find(2 * static_cast<Index>(t)));

  // Seeds: a vertical ray from the seed; the first triangle it meets tells the seed's cell.
  std::vector<Index> seed_cell(plc.seeds.size(), kNone);
  const double tol = m.mesh.tolerance;
  for (size_t r = 0; r < plc.seeds.size(); ++r) {
    const Vec3 s = plc.seeds[r];
    const RayHit hit = vertical_ray(P, plc.triangles, s);
    const Index best_t = hit.tri;
    const double best = hit.distance, best_z = hit.z;
    const std::string obj = fmt::format("region '{}'", plc.region_names[r]);
    if (best_t == kNone) {
      plc.problems.push_back({PlcProblemKind::SeedOutside,
                              fmt::format("{}: seed {} is not below or above any surface; expected "
                                          "it inside the model",
                                          obj, fmt_point(s)),
                              s,
                              {}});
      continue;
    }
    if (best <= tol) {
      const int surf = plc.triangle_surface[best_t];
      plc.problems.push_back(
          {PlcProblemKind::SeedOnSurface,
           fmt::format("{}: seed {} lies on surface '{}' (at a distance of {:.3g} m, within the tolerance); "
                       "expected a point strictly inside the region",
                       obj, fmt_point(s), sm.surfaces[surf].name, best),
           s,
           {surf}});
      continue;
    }
    // Which side of the triangle faces the seed?
    const bool seed_on_plus = (s.z - best_z) * normal[best_t].z > 0;
    seed_cell[r] = uf.find(2 * best_t + (seed_on_plus ? 0 : 1));
    if (outside.count(seed_cell[r])) {
      plc.problems.push_back(
          {PlcProblemKind::SeedOutside,
           fmt::format("{}: seed {} lies outside the model's outer boundary", obj, fmt_point(s)),
           s,
           {}});
      seed_cell[r] = kNone;
    }
  }

  // Cells -> regions.
  std::map<Index, int> cell_region;
  for (size_t r = 0; r < seed_cell.size(); ++r) {
    if (seed_cell[r] == kNone) continue;
    auto [it, fresh] = cell_region.emplace(seed_cell[r], static_cast<int>(r));
    if (!fresh)
      plc.problems.push_back(
          {PlcProblemKind::TwoSeeds,
           fmt::format("regions '{}' and '{}' are one closed cell: seeds {} and {} are not separated "
                       "by any surface (a hole in a surface between them, or a missing surface)",
                       plc.region_names[it->second], plc.region_names[r], fmt_point(plc.seeds[it->second]),
                       fmt_point(plc.seeds[r])),
           plc.seeds[r],
           {}});
  }
  auto region_of = [&](Index side) -> int {
    const Index c = uf.find(side);
    if (outside.count(c)) return kOutside;
    auto it = cell_region.find(c);
    return it == cell_region.end() ? kNoRegion : it->second;
  };
  plc.triangle_regions.resize(nt);
  plc.region_volume.assign(plc.seeds.size(), 0.0);
  const Vec3 o = 0.5 * (m.box.min + m.box.max);
  std::map<Index, double> cell_volume;
  std::map<Index, std::set<int>> cell_surfaces;
  std::map<Index, Vec3> cell_point;
  double outside_volume = 0;
  for (size_t t = 0; t < nt; ++t) {
    const auto& v = plc.triangles[t];
    // Signed volume of the tet (o, a, b, c): positive when the normal points away from o.
    const double vol = dot(P[v[0]] - o, cross(P[v[1]] - o, P[v[2]] - o)) / 6.0;
    for (int side = 0; side < 2; ++side) {
      const Index sid = 2 * static_cast<Index>(t) + side;
      const int r = region_of(sid);
      plc.triangle_regions[t][side] = r;
      // The cell on the + side sees the normal pointing into itself: its outward normal is -n.
      const double contribution = side == 0 ? -vol : vol;
      const Index c = uf.find(sid);
      if (r == kOutside)
        outside_volume += contribution;
      else {
        cell_volume[c] += contribution;
        cell_surfaces[c].insert(plc.triangle_surface[t]);
        cell_point.emplace(c, (P[v[0]] + P[v[1]] + P[v[2]]) / 3.0);
        if (r >= 0) plc.region_volume[r] += contribution;
      }
    }
  }
  plc.enclosed_volume = -outside_volume;
  plc.num_cells = static_cast<int>(cell_volume.size());
  for (const auto& [c, vol] : cell_volume) {
    if (cell_region.count(c)) continue;
    std::string names;
    for (int s : cell_surfaces[c]) names += (names.empty() ? "" : ", ") + sm.surfaces[s].name;
    plc.problems.push_back(
        {PlcProblemKind::NoSeed,
         fmt::format("a closed cell of {:.6g} m^3 bounded by {} has no region seed (near {}); "
                     "expected one region seed in every cell",
                     vol, names, fmt_point(cell_point[c])),
         cell_point[c], std::vector<int>(cell_surfaces[c].begin(), cell_surfaces[c].end())});
  }
  return plc;
}

int region_at(const Plc& plc, const Vec3& s, double tol) {
  const RayHit hit = vertical_ray(plc.points, plc.triangles, s);
  if (hit.tri == kNone) return kOutside;
  if (hit.distance <= tol) return kNoRegion;
  const auto& v = plc.triangles[hit.tri];
  const Vec3 n = cross(plc.points[v[1]] - plc.points[v[0]], plc.points[v[2]] - plc.points[v[0]]);
  return plc.triangle_regions[hit.tri][(s.z - hit.z) * n.z > 0 ? 0 : 1];
}

}  // namespace sbrm
