#include "meshing/plc.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <numeric>
#include <set>
#include <string>

#include "core/model.hpp"
#include "core/union_find.hpp"
#include "meshing/exact_predicates.hpp"

namespace sbrm {

namespace {

std::string fmt_point(const Vec3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x, p.y, p.z); }

// The triangle that a vertical line through s meets nearest to s (kNone if none) and that
// distance |z - s.z|, decided exactly. With (dx, dy) = (0, 0) the line through s meets the closed
// triangles over or under s: through an edge or a vertex it meets every facet there; a vertical
// triangle only when s lies on it (distance 0; the line runs in it). With dx, dy in {-1, 1} it is
// the line through s + (dx e, dy e^2) for an infinitesimal e > 0 (a symbolic perturbation): it
// meets no edge, no vertex and no vertical triangle, so it enters exactly one of the wedges between
// the facets around an edge or a vertex over or under s, and the facet it meets first bounds the
// cell that s lies in (when s lies on no facet). Ties of the distance are broken by the
// perturbation, then by the lower triangle index.
struct RayHit {
  Index tri = kNone;
  double distance = INFINITY;
};
RayHit vertical_ray(const std::vector<Vec3>& P, const std::vector<std::array<Index, 3>>& tris, const Vec3& s,
                    int dx, int dy) {
  RayHit h;
  exact::Triangle best;
  Index on_vertical = kNone;  // the first vertical triangle that s lies on
  for (size_t t = 0; t < tris.size(); ++t) {
    const exact::Triangle T{P[tris[t][0]], P[tris[t][1]], P[tris[t][2]]};
    // Bounding box first (exact comparisons; the perturbed line meets a subset of the closed hits).
    if (s.x < std::min({T[0].x, T[1].x, T[2].x}) || s.x > std::max({T[0].x, T[1].x, T[2].x}) ||
        s.y < std::min({T[0].y, T[1].y, T[2].y}) || s.y > std::max({T[0].y, T[1].y, T[2].y}))
      continue;
    const int o = exact::orientation_xy(T[0], T[1], T[2]);
    if (o == 0) {  // vertical
      if (dx == 0 && on_vertical == kNone && !exact::collinear(T[0], T[1], T[2]) &&
          exact::triangle_has_on(T[0], T[1], T[2], s))
        on_vertical = static_cast<Index>(t);
      continue;
    }
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k) {
      const Vec3 &p = T[k], &q = T[(k + 1) % 3];
      int side = exact::orientation_xy(p, q, s);
      // On the edge's line: the perturbation decides, by the derivatives of det[q - p, s - p]
      // in x (p.y - q.y) and then in y (q.x - p.x). Not both 0: p and q differ in x-y.
      if (side == 0 && dx != 0)
        side = p.y != q.y ? (dx * (p.y - q.y) > 0 ? 1 : -1) : (dy * (q.x - p.x) > 0 ? 1 : -1);
      inside = side == o || side == 0;
    }
    if (!inside) continue;
    if (h.tri == kNone || exact::compare_vertical_distance(s, T, best, dx, dy) < 0) {
      h.tri = static_cast<Index>(t);
      best = T;
    }
  }
  if (h.tri != kNone) h.distance = exact::vertical_distance(s, best);
  if (on_vertical != kNone && (h.tri == kNone || h.distance > 0 || on_vertical < h.tri)) h = {on_vertical, 0};
  return h;
}

// Where a point lies: the nearest facet over or under it (closed), that distance, and the side of
// a facet facing it, from the perturbed vertical line: the first of the four perturbations that
// meets a facet (the others only matter at the rim of the facets' projection, where a model's
// point lies on a vertical side, distance 0, so for a PLC without sides).
struct Located {
  Index tri = kNone;  // nearest facet over or under s, kNone if none
  double distance = INFINITY;
  Index side = kNone;  // 2t (the side the normal of triangle t points to) or 2t + 1, facing s
};
Located locate(const std::vector<Vec3>& P, const std::vector<std::array<Index, 3>>& tris, const Vec3& s) {
  Located l;
  const RayHit closed = vertical_ray(P, tris, s, 0, 0);
  l.tri = closed.tri;
  l.distance = closed.distance;
  if (closed.tri == kNone || closed.distance == 0) return l;
  RayHit hit;
  for (const auto& [dx, dy] : {std::pair{1, 1}, std::pair{-1, 1}, std::pair{1, -1}, std::pair{-1, -1}})
    if ((hit = vertical_ray(P, tris, s, dx, dy)).tri != kNone) break;
  if (hit.tri == kNone) hit = closed;
  const auto& v = tris[hit.tri];
  l.side = 2 * hit.tri + (exact::orientation(P[v[0]], P[v[1]], P[v[2]], s) > 0 ? 0 : 1);
  return l;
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
    case PlcProblemKind::NearContact:
      return "near_contact";
    case PlcProblemKind::ThinWedge:
      return "thin_wedge";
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

  // Edges and their incident triangles (sorted by edge key).
  struct EdgeUse {
    Index a, b;  // a < b
    Index tri;
    Index opposite;
    bool forward;  // the triangle runs a -> b: its normal is (b - a) x (opposite - a), turned forward
  };
  std::vector<EdgeUse> uses;
  uses.reserve(3 * nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& v = plc.triangles[t];
    for (int k = 0; k < 3; ++k) {
      Index a = v[k], b = v[(k + 1) % 3];
      const bool forward = a < b;
      if (!forward) std::swap(a, b);
      uses.push_back({a, b, static_cast<Index>(t), v[(k + 2) % 3], forward});
    }
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.a != y.a ? x.a < y.a : (x.b != y.b ? x.b < y.b : x.tri < y.tri);
  });

  // Sides of triangles: 2t = the side the normal points to, 2t+1 the other. Around every edge the
  // triangles are ordered by angle; the space between two consecutive ones joins their facing sides.
  // Both decided exactly: the order by orientation predicates, the sides by the triangles' corner
  // order.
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
      // The facets in counter-clockwise order about the axis d = pb - pa, decided exactly
      // (exact::order_around_edge; degenerate facets and facets at one angle by index). Two facets
      // need no order.
      std::vector<const EdgeUse*> around;
      for (size_t u = i; u < j; ++u) around.push_back(&uses[u]);
      if (k > 2) {
        std::vector<Vec3> corners;
        for (const EdgeUse* e : around) corners.push_back(P[e->opposite]);
        const std::vector<size_t> order = exact::order_around_edge(pa, pb, corners);
        std::vector<const EdgeUse*> sorted;
        for (size_t u : order) sorted.push_back(around[u]);
        around = std::move(sorted);
      }
      for (size_t u = 0; u < around.size(); ++u) {
        const EdgeUse& lo = *around[u];
        const EdgeUse& hi = *around[(u + 1) % around.size()];
        // The wedge from lo (counter-clockwise about d) to hi: lo's side facing +rotation, hi's
        // side facing -rotation. A facet running a -> b has its normal (b - a) x (c - a) turned
        // forward (+rotation); one running b -> a backward.
        uf.unite(2 * lo.tri + (lo.forward ? 0 : 1), 2 * hi.tri + (hi.forward ? 1 : 0));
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

  // Seeds: a vertical ray from the seed; the first triangle it meets tells the seed's cell (locate).
  std::vector<Index> seed_cell(plc.seeds.size(), kNone);
  const double tol = m.mesh.tolerance;
  for (size_t r = 0; r < plc.seeds.size(); ++r) {
    const Vec3 s = plc.seeds[r];
    const Located at = locate(P, plc.triangles, s);
    const Index best_t = at.tri;
    const double best = at.distance;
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
    seed_cell[r] = uf.find(at.side);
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
  const Located at = locate(plc.points, plc.triangles, s);
  if (at.tri == kNone) return kOutside;
  if (at.distance <= tol) return kNoRegion;
  return plc.triangle_regions[at.side / 2][at.side % 2];
}

}  // namespace sbrm
