#include "meshing/wells.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "meshing/exact_predicates.hpp"

namespace sbrm {
namespace {

// A polyline with its cumulative arc length.
struct Path {
  std::vector<Vec3> p;
  std::vector<double> s;
  explicit Path(std::vector<Vec3> pts) : p(std::move(pts)), s(p.size(), 0.0) {
    for (size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + distance(p[i - 1], p[i]);
  }
  double length() const { return s.back(); }
  Vec3 at(double t) const {
    if (t <= 0) return p.front();
    if (t >= length()) return p.back();
    const size_t i = static_cast<size_t>(std::upper_bound(s.begin(), s.end(), t) - s.begin());
    const double f = (t - s[i - 1]) / (s[i] - s[i - 1]);
    return (1 - f) * p[i - 1] + f * p[i];
  }
};

struct Crossing {
  double s;  // arc length along the trajectory
  Vec3 point;
  Index tri;
};

// Segment [a, b] against triangle (p0, p1, p2): whether they meet, decided exactly (closed
// segment, closed triangle; a segment in the triangle's plane, a well along a surface, has no
// single crossing and does not count), and the parameter t in [0, 1] of the point where they meet,
// computed in floating point.
bool segment_hits(const Vec3& a, const Vec3& b, const Vec3& p0, const Vec3& p1, const Vec3& p2, double& t) {
  const int oa = exact::orientation(p0, p1, p2, a), ob = exact::orientation(p0, p1, p2, b);
  if (oa == ob) return false;  // both on one side, or both in the plane (or a degenerate triangle)
  if (!exact::segment_meets_triangle(a, b, p0, p1, p2)) return false;
  if (oa == 0 || ob == 0) {
    t = oa == 0 ? 0 : 1;
    return true;
  }
  // Moller-Trumbore's t; a crossing segment is not parallel, but det may round to 0 when it
  // nearly is: then the ratio of the signed volumes.
  const Vec3 d = b - a, e1 = p1 - p0, e2 = p2 - p0;
  const double det = dot(e1, cross(d, e2));
  if (det != 0) {
    const double inv = 1.0 / det;
    t = dot(e2, cross(a - p0, e1)) * inv;
  } else {
    const Vec3 n = cross(e1, e2);
    const double va = dot(a - p0, n), vb = dot(b - p0, n);
    t = va / (va - vb);
  }
  if (!std::isfinite(t)) t = 0.5;  // both volumes round to 0 too: the segment is that close to the plane
  t = std::clamp(t, 0.0, 1.0);     // rounding: the exact t is in [0, 1]
  return true;
}

// Inserts p into the PLC where it lies in triangle `tri`: at a vertex (snapped), on an edge (every
// triangle on that edge is split) or inside (the triangle becomes three). Returns the point index.
Index insert_point(Plc& plc, Index tri, const Vec3& p) {
  const auto v = plc.triangles[tri];
  const Vec3 a = plc.points[v[0]], b = plc.points[v[1]], c = plc.points[v[2]];
  const double lmin = std::min({distance(a, b), distance(b, c), distance(c, a)});
  for (int k = 0; k < 3; ++k)
    if (distance(plc.points[v[k]], p) <= 0.1 * lmin) return v[k];  // geometric choice (wells.hpp)
  // Barycentric coordinates of p's projection.
  const Vec3 n = cross(b - a, c - a);
  const double n2 = dot(n, n);
  const double l0 = dot(cross(c - b, p - b), n) / n2, l1 = dot(cross(a - c, p - c), n) / n2;
  const double l2 = 1 - l0 - l1;
  const double l[3] = {l0, l1, l2};
  const Index id = static_cast<Index>(plc.points.size());
  auto add_triangle = [&](Index parent, std::array<Index, 3> t) {
    plc.triangles.push_back(t);
    plc.triangle_surface.push_back(plc.triangle_surface[parent]);
    plc.triangle_facet.push_back(plc.triangle_facet[parent]);
    plc.triangle_regions.push_back(plc.triangle_regions[parent]);
  };
  for (int k = 0; k < 3; ++k) {
    if (l[k] > 0.02) continue;  // geometric choice (wells.hpp)
    // Near the edge opposite vertex k: put the point on the edge, split every triangle on it.
    const Index ea = v[(k + 1) % 3], eb = v[(k + 2) % 3];
    const Vec3 A = plc.points[ea], B = plc.points[eb];
    const double f = std::clamp(dot(p - A, B - A) / dot(B - A, B - A), 0.0, 1.0);
    const Vec3 q = (1 - f) * A + f * B;
    // The projection may land on (or next to) an end of the edge: use that vertex.
    if (distance(q, A) <= 0.1 * lmin) return ea;
    if (distance(q, B) <= 0.1 * lmin) return eb;
    plc.points.push_back(q);
    const size_t nt = plc.triangles.size();
    for (size_t t = 0; t < nt; ++t) {
      auto& T = plc.triangles[t];
      for (int j = 0; j < 3; ++j) {
        const Index x = T[j], y = T[(j + 1) % 3], z = T[(j + 2) % 3];
        if ((x == ea && y == eb) || (x == eb && y == ea)) {
          T = {x, id, z};
          add_triangle(static_cast<Index>(t), {id, y, z});
          break;
        }
      }
    }
    return id;
  }
  plc.points.push_back(p);
  plc.triangles[tri] = {v[0], v[1], id};
  add_triangle(tri, {v[1], v[2], id});
  add_triangle(tri, {v[2], v[0], id});
  return id;
}

// Distance from p to triangle abc (closest point by regions, Ericson 5.1.5).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return distance(p, a);
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return distance(p, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return distance(p, a + (d1 / (d1 - d3)) * ab);
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return distance(p, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return distance(p, a + (d2 / (d2 - d6)) * ac);
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return distance(p, b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b));
  const double denom = 1 / (va + vb + vc);
  return distance(p, a + (vb * denom) * ab + (vc * denom) * ac);
}

}  // namespace

std::optional<WellOnSurface> find_well_on_surface(const Model& m, const Plc& plc) {
  const double tol = m.mesh.tolerance;
  const double step = std::max(m.well_spacing() / 2, 4 * tol);
  // The surface within the tolerance of p, or -1.
  auto surface_at = [&](const Vec3& p) {
    for (size_t t = 0; t < plc.triangles.size(); ++t) {
      const auto& v = plc.triangles[t];
      const Vec3 &a = plc.points[v[0]], &b = plc.points[v[1]], &c = plc.points[v[2]];
      bool far = false;
      for (int k = 0; k < 3 && !far; ++k)
        far = std::min({a[k], b[k], c[k]}) > p[k] + tol || std::max({a[k], b[k], c[k]}) < p[k] - tol;
      if (!far && point_triangle_distance(p, a, b, c) <= tol) return plc.triangle_surface[t];
    }
    return -1;
  };
  for (size_t w = 0; w < m.wells.size(); ++w) {
    const WellDef& wd = m.wells[w];
    std::vector<Vec3> pts = wd.polyline;
    if (wd.curve) {
      pts.clear();
      for (double u : wd.curve->params_by_length(step)) pts.push_back(wd.curve->point(u));
    }
    std::vector<Vec3> samples;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const int n = std::max(1, static_cast<int>(std::ceil(distance(pts[i], pts[i + 1]) / step)));
      for (int k = 0; k < n; ++k)
        samples.push_back(pts[i] + (static_cast<double>(k) / n) * (pts[i + 1] - pts[i]));
    }
    if (!pts.empty()) samples.push_back(pts.back());
    WellOnSurface run;
    for (size_t i = 0; i < samples.size(); ++i) {
      const int s = surface_at(samples[i]);
      if (s >= 0 && run.surface < 0) {
        run = {static_cast<Index>(w), s, samples[i], samples[i], 0};
      } else if (s >= 0) {
        run.length += distance(samples[i - 1], samples[i]);
        run.to = samples[i];
      }
      if ((s < 0 || i + 1 == samples.size()) && run.surface >= 0) {
        if (run.length > 2 * tol) return run;
        run = WellOnSurface{};
      }
    }
  }
  return std::nullopt;
}

PlacedWells place_wells(const Model& m, Plc& plc) {
  PlacedWells out;
  const double spacing = m.well_spacing();
  const double tol = m.mesh.tolerance;
  std::vector<std::pair<size_t, size_t>> pending;  // (well, index in nodes) of extra points, to renumber
  for (size_t w = 0; w < m.wells.size(); ++w) {
    const WellDef& wd = m.wells[w];
    out.names.push_back(wd.name);
    std::vector<Vec3> pts = wd.polyline;
    if (wd.curve) {
      pts.clear();
      for (double u : wd.curve->params_by_length(spacing / 8)) pts.push_back(wd.curve->point(u));
    }
    const Path path(pts);
    // Crossings with the surfaces (deduplicated: a trajectory through an edge or a vertex hits
    // several triangles at one point).
    std::vector<Crossing> cr;
    for (size_t i = 0; i + 1 < pts.size(); ++i) {
      const Vec3 a = pts[i], b = pts[i + 1];
      Vec3 lo = a, hi = a;
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(a[k], b[k]) - tol;  // a margin of the candidates; the test is exact
        hi[k] = std::max(a[k], b[k]) + tol;
      }
      for (size_t t = 0; t < plc.triangles.size(); ++t) {
        const auto& v = plc.triangles[t];
        const Vec3 &p0 = plc.points[v[0]], &p1 = plc.points[v[1]], &p2 = plc.points[v[2]];
        bool out_of_box = false;
        for (int k = 0; k < 3 && !out_of_box; ++k)
          out_of_box = std::max({p0[k], p1[k], p2[k]}) < lo[k] || std::min({p0[k], p1[k], p2[k]}) > hi[k];
        if (out_of_box) continue;
        double tt = 0;
        if (!segment_hits(a, b, p0, p1, p2, tt)) continue;
        const Vec3 x = (1 - tt) * a + tt * b;
        const double s = path.s[i] + tt * (path.s[i + 1] - path.s[i]);
        // One crossing within the model's tolerance: a geometric choice (wells.hpp).
        const bool dup =
            std::any_of(cr.begin(), cr.end(), [&](const Crossing& c) { return distance(c.point, x) <= tol; });
        if (!dup) cr.push_back({s, x, static_cast<Index>(t)});
      }
    }
    // A trajectory that ends on a surface within the tolerance but on the inner side of it by
    // rounding (a flat top evaluated at 10 + 2e-15 and a well ending at z = 10) crosses nothing in
    // exact arithmetic; its end node would lie 1e-15 from a facet and TetGen would make a flat tet
    // there. Such an end is a crossing: the end projected onto the nearest triangle within the
    // tolerance (a geometric choice: the model's tolerance, wells.hpp).
    for (const bool start : {true, false}) {
      if (pts.empty()) break;
      const Vec3 e = start ? pts.front() : pts.back();
      if (std::any_of(cr.begin(), cr.end(), [&](const Crossing& c) { return distance(c.point, e) <= tol; }))
        continue;
      double best = tol;
      Index tri = kNone;
      for (size_t t = 0; t < plc.triangles.size(); ++t) {
        const auto& v = plc.triangles[t];
        const double dist = point_triangle_distance(e, plc.points[v[0]], plc.points[v[1]], plc.points[v[2]]);
        if (dist <= best) {
          best = dist;
          tri = static_cast<Index>(t);
        }
      }
      if (tri == kNone) continue;
      const auto& v = plc.triangles[tri];
      const Vec3 &p0 = plc.points[v[0]], n = cross(plc.points[v[1]] - p0, plc.points[v[2]] - p0);
      const double n2 = dot(n, n);
      const Vec3 x = n2 > 0 ? e - (dot(e - p0, n) / n2) * n : e;  // on the triangle's plane
      cr.push_back({start ? 0.0 : path.length(), x, tri});
    }
    std::sort(cr.begin(), cr.end(), [](const Crossing& a, const Crossing& b) { return a.s < b.s; });
    // Insert the crossings into the PLC (re-locating each: earlier insertions split triangles).
    std::vector<Index> cross_id;
    std::vector<int> cross_surface;
    for (const Crossing& c : cr) {
      Index tri = c.tri;
      double best = INFINITY;
      for (size_t t = 0; t < plc.triangles.size(); ++t) {
        if (plc.triangle_surface[t] != plc.triangle_surface[c.tri]) continue;
        const auto& v = plc.triangles[t];
        const Vec3 &a = plc.points[v[0]], &b = plc.points[v[1]], &cc = plc.points[v[2]];
        const Vec3 n = cross(b - a, cc - a);
        const double n2 = dot(n, n);
        if (n2 == 0) continue;  // degenerate: a rounding guard (wells.hpp)
        const double l0 = dot(cross(cc - b, c.point - b), n) / n2,
                     l1 = dot(cross(a - cc, c.point - cc), n) / n2;
        const double l2 = 1 - l0 - l1;
        const double outside = std::max({-l0, -l1, -l2, 0.0}) + std::abs(dot(c.point - a, n)) / std::sqrt(n2);
        if (outside < best) {
          best = outside;
          tri = static_cast<Index>(t);
        }
      }
      cross_surface.push_back(plc.triangle_surface[tri]);
      cross_id.push_back(insert_point(plc, tri, c.point));
      ++out.crossings;
    }
    // Pieces between breakpoints; keep those inside a region, sampled at the spacing.
    std::vector<double> bs{0.0};
    for (const Crossing& c : cr) bs.push_back(c.s);
    bs.push_back(path.length());
    std::vector<WellNode> nodes;
    auto add_node = [&](WellNode n) {
      if (!nodes.empty() && nodes.back().point == n.point && n.point != kNone) return;
      nodes.push_back(n);
    };
    for (size_t k = 0; k + 1 < bs.size(); ++k) {
      const double s0 = bs[k], s1 = bs[k + 1];
      if (s1 - s0 <= tol) continue;  // geometric choice: the model's tolerance (wells.hpp)
      const int region = region_at(plc, path.at(0.5 * (s0 + s1)), tol);
      if (region < 0) continue;
      // 1 - 1e-12: a rounding guard (wells.hpp).
      const int segs = std::max(1, static_cast<int>(std::ceil((s1 - s0) / spacing * (1 - 1e-12))));
      for (int i = 0; i <= segs; ++i) {
        const bool first = i == 0, last = i == segs;
        if ((first && k > 0) || (last && k + 1 < bs.size() - 1)) {
          const size_t c = first ? k - 1 : k;  // the crossing at this breakpoint
          add_node({cross_id[c], plc.points[cross_id[c]], cross_surface[c]});
        } else {
          const Vec3 p = path.at(s0 + (s1 - s0) * i / segs);
          pending.emplace_back(w, nodes.size());
          add_node({kNone, p, -1});
          out.extra_points.push_back(p);
          out.extra_point_well.push_back(static_cast<int>(w));
        }
      }
    }
    if (nodes.empty())
      throw InvalidInput(
          {{wd.where, fmt::format("well '{}'", wd.name),
            "the trajectory lies entirely outside the model's regions; expected it to run inside"}});
    out.nodes.push_back(std::move(nodes));
  }
  // Extra points follow all PLC points (the PLC grew while wells were placed).
  for (size_t k = 0; k < pending.size(); ++k) {
    auto [w, i] = pending[k];
    out.nodes[w][i].point = static_cast<Index>(plc.points.size() + k);
  }
  return out;
}

std::vector<double> well_sizing(const Plc& plc, const PlacedWells& wells, double size, double growth,
                                double far) {
  std::vector<Vec3> at;
  for (const auto& nodes : wells.nodes)
    for (const auto& n : nodes) at.push_back(n.position);
  // Only points near a well get a size: size + growth * distance while that is below `far`.
  // Elsewhere the size is 0, which TetGen reads as "no size here", so the rest of the mesh is as
  // without -m (sizes everywhere made TetGen 1.5 ignore -a and produce flat tets on the curved
  // surfaces at 1.9M tets; measured on the paper's model).
  std::vector<double> out;
  out.reserve(plc.points.size() + wells.extra_points.size());
  auto size_at = [&](const Vec3& p) {
    double d = INFINITY;
    for (const Vec3& q : at) d = std::min(d, distance(p, q));
    const double s = size + growth * d;
    return s < far ? s : 0.0;
  };
  for (const Vec3& p : plc.points) out.push_back(size_at(p));
  for (const Vec3& p : wells.extra_points) out.push_back(std::max(size_at(p), size));
  return out;
}

}  // namespace sbrm
