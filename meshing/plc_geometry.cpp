// The geometric bound of a PLC (plc_geometry.hpp): junction wedges and the closest approach.
// CGAL (box_intersection_d, exact rational distances) stays inside this file.

#include "meshing/plc_geometry.hpp"

#include <CGAL/Bbox_3.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_3.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <unordered_map>

#include "meshing/box_pairs.hpp"
#include "meshing/exact_predicates.hpp"

namespace sbrm {
namespace {

using QK = CGAL::Simple_cartesian<CGAL::Exact_rational>;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, Index>;

QK::Point_3 q(const Vec3& p) { return {p.x, p.y, p.z}; }

// The point of triangle (a, b, c) closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + (vb * denom) * ab + (vc * denom) * ac;
}

// The closest points of segments [p1, q1] and [p2, q2] (Ericson 5.1.9).
void closest_on_segments(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2, Vec3& c1, Vec3& c2) {
  const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = dot(d1, d1), e = dot(d2, d2), f = dot(d2, r);
  double s = 0, t = 0;
  if (a <= 0 && e <= 0) {
  } else if (a <= 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = dot(d1, r);
    if (e <= 0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = dot(d1, d2), denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  c1 = p1 + s * d1;
  c2 = p2 + t * d2;
}

using Tri = std::array<Vec3, 3>;

// The distance between two triangles that do not intersect, and its closest points: the smallest
// of the vertex-triangle and edge-edge distances.
double triangle_distance(const Tri& A, const Tri& B, Vec3& on_a, Vec3& on_b) {
  double best = INFINITY;
  auto take = [&](const Vec3& x, const Vec3& y) {
    const double d = distance(x, y);
    if (d < best) {
      best = d;
      on_a = x;
      on_b = y;
    }
  };
  for (int i = 0; i < 3; ++i) {
    take(A[i], closest_on_triangle(A[i], B[0], B[1], B[2]));
    take(closest_on_triangle(B[i], A[0], A[1], A[2]), B[i]);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Vec3 x, y;
      closest_on_segments(A[i], A[(i + 1) % 3], B[j], B[(j + 1) % 3], x, y);
      take(x, y);
    }
  return best;
}

// The exact squared distance of two triangles that do not intersect, compared with tol^2: -1 when
// smaller, 0 equal, 1 larger.
int compare_gap_exactly(const Tri& A, const Tri& B, double tol) {
  const QK::Triangle_3 ta(q(A[0]), q(A[1]), q(A[2])), tb(q(B[0]), q(B[1]), q(B[2]));
  QK::FT best = -1;
  auto take = [&](const QK::FT& d) {
    if (best < 0 || d < best) best = d;
  };
  for (int i = 0; i < 3; ++i) {
    take(CGAL::squared_distance(q(A[i]), tb));
    take(CGAL::squared_distance(q(B[i]), ta));
    for (int j = 0; j < 3; ++j)
      take(CGAL::squared_distance(QK::Segment_3(q(A[i]), q(A[(i + 1) % 3])),
                                  QK::Segment_3(q(B[j]), q(B[(j + 1) % 3]))));
  }
  const QK::FT t2 = QK::FT(tol) * QK::FT(tol);
  return best < t2 ? -1 : (best == t2 ? 0 : 1);
}

// Pairs of facets that may lie within `within` of each other, that share no vertex and do not lie
// near each other on one surface (a vertex of one a vertex or an edge neighbour of the other's),
// with their double distance; only those at most `within` apart.
class GapSearch {
 public:
  /// `boxes`: also the triangles' boxes, for within() (gap() needs only the adjacency).
  explicit GapSearch(const Plc& plc, bool boxes = true) : plc_(plc) {
    // Per point, its edge neighbours, one sorted row per point (counted, filled, each row sorted
    // and made unique in place).
    const size_t np = plc.points.size();
    std::vector<size_t> fill(np + 1, 0);
    for (const auto& t : plc.triangles)
      for (Index v : t) fill[v + 1] += 2;
    for (size_t i = 0; i < np; ++i) fill[i + 1] += fill[i];
    std::vector<Index> all(fill[np]);
    {
      std::vector<size_t> at(fill.begin(), fill.end() - 1);
      for (const auto& t : plc.triangles)
        for (int k = 0; k < 3; ++k) {
          all[at[t[k]]++] = t[(k + 1) % 3];
          all[at[t[k]]++] = t[(k + 2) % 3];
        }
    }
    nbr_start_.assign(np + 1, 0);
    nbr_.reserve(all.size() / 2);
    for (size_t i = 0; i < np; ++i) {
      const auto b = all.begin() + static_cast<std::ptrdiff_t>(fill[i]),
                 e = all.begin() + static_cast<std::ptrdiff_t>(fill[i + 1]);
      std::sort(b, e);
      nbr_.insert(nbr_.end(), b, std::unique(b, e));
      nbr_start_[i + 1] = nbr_.size();
    }
    for (size_t t = 0; boxes && t < plc.triangles.size(); ++t) {
      const auto& v = plc.triangles[t];
      if (exact::collinear(plc.points[v[0]], plc.points[v[1]], plc.points[v[2]])) continue;  // the check's
      CGAL::Bbox_3 bb;
      for (int k = 0; k < 3; ++k) {
        const Vec3& p = plc.points[v[k]];
        bb += CGAL::Bbox_3(p.x, p.y, p.z, p.x, p.y, p.z);
      }
      bbox_ += bb;
      tight_.push_back(bb);
      tri_.push_back(static_cast<Index>(t));
    }
  }

  double diagonal() const {
    if (tri_.empty()) return 0;
    return std::hypot(bbox_.xmax() - bbox_.xmin(), bbox_.ymax() - bbox_.ymin(), bbox_.zmax() - bbox_.zmin());
  }

  std::vector<FacetGap> within(double d) const {
    const double h = 0.5 * d;
    std::vector<Box3> boxes;
    boxes.reserve(tri_.size());
    for (const CGAL::Bbox_3& b : tight_)
      boxes.push_back(
          {{b.xmin() - h, b.ymin() - h, b.zmin() - h}, {b.xmax() + h, b.ymax() + h, b.zmax() + h}});
    const unsigned nthreads = worker_threads(6 * tri_.size());
    std::vector<std::vector<FacetGap>> found(nthreads);
    auto visit = [&](Index i, Index j, unsigned w) {
      if (auto g = gap(tri_[i], tri_[j], d)) found[w].push_back(*g);
    };
    if (!for_each_box_pair(boxes, nthreads, visit)) {  // boxes too unevenly spread for a grid
      std::vector<Box> cboxes;
      cboxes.reserve(boxes.size());
      for (size_t i = 0; i < boxes.size(); ++i) {
        const Box3& b = boxes[i];
        cboxes.emplace_back(CGAL::Bbox_3(b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]),
                            static_cast<Index>(i));
      }
      CGAL::box_self_intersection_d(
          cboxes.begin(), cboxes.end(), [&](const Box& a, const Box& b) { visit(a.info(), b.info(), 0); },
          std::ptrdiff_t(1000));
    }
    std::vector<FacetGap> out;
    for (auto& f : found) out.insert(out.end(), f.begin(), f.end());
    sort_gaps(out);
    return out;
  }

  static void sort_gaps(std::vector<FacetGap>& out) {
    std::sort(out.begin(), out.end(), [](const FacetGap& x, const FacetGap& y) {
      return x.gap_m != y.gap_m ? x.gap_m < y.gap_m
                                : std::pair(x.tri_a, x.tri_b) < std::pair(y.tri_a, y.tri_b);
    });
  }

  // Two triangles of the PLC (any order) apart as above and at most d apart: their gap.
  std::optional<FacetGap> gap(Index ta, Index tb, double d) const {
    if (ta > tb) std::swap(ta, tb);
    if (!apart(ta, tb)) return std::nullopt;
    FacetGap g;
    g.tri_a = ta;
    g.tri_b = tb;
    g.gap_m = triangle_distance(tri(ta), tri(tb), g.on_a, g.on_b);
    if (!(g.gap_m <= d)) return std::nullopt;
    g.surface_a = plc_.triangle_surface[ta];
    g.surface_b = plc_.triangle_surface[tb];
    if (g.surface_a > g.surface_b) {
      std::swap(g.surface_a, g.surface_b);
      std::swap(g.tri_a, g.tri_b);
      std::swap(g.on_a, g.on_b);
    }
    return g;
  }

  Tri tri(Index t) const {
    const auto& v = plc_.triangles[t];
    return {plc_.points[v[0]], plc_.points[v[1]], plc_.points[v[2]]};
  }

 private:
  bool adjacent(Index u, Index w) const {
    return std::binary_search(nbr_.begin() + nbr_start_[u], nbr_.begin() + nbr_start_[u + 1], w);
  }
  bool apart(Index ta, Index tb) const {
    const auto& a = plc_.triangles[ta];
    const auto& b = plc_.triangles[tb];
    const bool same_surface = plc_.triangle_surface[ta] == plc_.triangle_surface[tb];
    for (Index u : a)
      for (Index w : b)
        if (u == w || (same_surface && adjacent(u, w))) return false;
    return true;
  }

  const Plc& plc_;
  std::vector<Index> nbr_;         // per point: the points it shares an edge with, sorted
  std::vector<size_t> nbr_start_;  // the rows of nbr_
  std::vector<CGAL::Bbox_3> tight_;
  std::vector<Index> tri_;  // the non-degenerate triangles
  CGAL::Bbox_3 bbox_;
};

std::string box_edge_name(const Vec3& p) { return fmt::format("box edge x={:g} y={:g}", p.x, p.y); }

}  // namespace

PlcGeometry measure_plc_geometry(const Plc& plc, const std::vector<std::vector<Index>>& curve_points,
                                 const std::vector<std::string>& curve_names) {
  const auto t0 = std::chrono::steady_clock::now();
  PlcGeometry g;
  const auto& P = plc.points;
  auto key = [](Index a, Index b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
  };
  std::unordered_map<std::uint64_t, int> edge_curve;
  for (size_t c = 0; c < curve_points.size(); ++c)
    for (size_t i = 0; i + 1 < curve_points[c].size(); ++i)
      edge_curve.emplace(key(curve_points[c][i], curve_points[c][i + 1]), static_cast<int>(c));

  struct Use {
    std::uint64_t edge;
    Index a, b;  // a < b
    Index tri, opposite;
    bool forward;  // the triangle runs a -> b
  };
  std::vector<Use> uses;
  uses.reserve(3 * plc.triangles.size());
  for (size_t t = 0; t < plc.triangles.size(); ++t) {
    const auto& v = plc.triangles[t];
    for (int k = 0; k < 3; ++k) {
      Index a = v[k], b = v[(k + 1) % 3];
      const bool forward = a < b;
      if (!forward) std::swap(a, b);
      uses.push_back({key(a, b), a, b, static_cast<Index>(t), v[(k + 2) % 3], forward});
    }
  }
  std::sort(uses.begin(), uses.end(),
            [](const Use& x, const Use& y) { return x.edge != y.edge ? x.edge < y.edge : x.tri < y.tri; });

  std::map<std::string, JunctionWedge> per_curve;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].edge == uses[i].edge) ++j;
    const size_t k = j - i;
    bool two_surfaces = false;
    for (size_t u = i; u < j; ++u)
      two_surfaces |= plc.triangle_surface[uses[u].tri] != plc.triangle_surface[uses[i].tri];
    if (k < 2 || (k == 2 && !two_surfaces)) {
      i = j;
      continue;
    }
    ++g.junction_edges;
    const Vec3 pa = P[uses[i].a], pb = P[uses[i].b];
    std::vector<Vec3> corners;
    for (size_t u = i; u < j; ++u) corners.push_back(P[uses[u].opposite]);
    const std::vector<size_t> order = exact::order_around_edge(pa, pb, corners);
    const Vec3 e = (pb - pa) / norm(pb - pa);
    auto perp = [&](const Vec3& c) {
      const Vec3 v = c - pa;
      return v - dot(v, e) * e;
    };
    std::string name;
    int curve_id = -1;
    if (auto it = edge_curve.find(uses[i].edge); it != edge_curve.end()) {
      curve_id = it->second;
      name = curve_names[curve_id];
    } else {
      bool all_sides = true;
      for (size_t u = i; u < j; ++u)
        all_sides &= plc.surfaces[plc.triangle_surface[uses[u].tri]].kind == SurfaceKind::Side;
      name = all_sides ? box_edge_name(pa) : "edge";
    }
    JunctionWedge& jw = per_curve.try_emplace(name).first->second;
    if (jw.edges++ == 0) {
      jw.curve = name;
      jw.curve_id = curve_id;
      jw.angle_deg = INFINITY;
    }
    for (size_t u = 0; u < k; ++u) {
      const Use& lo = uses[i + order[u]];
      const Use& hi = uses[i + order[(u + 1) % k]];
      const Vec3 &c_lo = P[lo.opposite], &c_hi = P[hi.opposite];
      if (exact::collinear(pa, pb, c_lo) || exact::collinear(pa, pb, c_hi))
        continue;  // degenerate: the check's
      // The wedge from lo counter-clockwise to hi holds the region on lo's side facing +rotation
      // (plc.cpp: a facet running a -> b has its normal turned forward).
      const int region = plc.triangle_regions.empty() ? -1 : plc.triangle_regions[lo.tri][lo.forward ? 0 : 1];
      if (region < 0) continue;  // outside the model (or in no region: the check's)
      const Vec3 ul = perp(c_lo), uh = perp(c_hi);
      const double mag = std::atan2(std::abs(dot(e, cross(ul, uh))), dot(ul, uh));  // in [0, pi]
      const int o = exact::orientation(pa, pb, c_lo, c_hi);
      double angle;
      if (o > 0)
        angle = mag;
      else if (o < 0)
        angle = 2 * std::numbers::pi - mag;
      else
        angle = exact::coplanar_orientation(pa, pb, c_lo, c_hi) > 0 ? 0.0 : std::numbers::pi;
      angle *= kDeg;
      if (angle < jw.angle_deg) {
        jw.angle_deg = angle;
        jw.surface_a = plc.triangle_surface[lo.tri];
        jw.surface_b = plc.triangle_surface[hi.tri];
        jw.region = region;
        jw.where = 0.5 * (pa + pb);
        jw.edge_from = pa;
        jw.edge_to = pb;
      }
    }
    i = j;
  }
  for (auto& [name, jw] : per_curve)
    if (std::isfinite(jw.angle_deg)) g.junctions.push_back(jw);
  std::sort(g.junctions.begin(), g.junctions.end(), [](const JunctionWedge& x, const JunctionWedge& y) {
    return x.angle_deg != y.angle_deg ? x.angle_deg < y.angle_deg : x.curve < y.curve;
  });

  // The closest approach: search within a distance that grows until a pair is found.
  const GapSearch search(plc);
  const double diag = search.diagonal();
  for (double d = 1e-6 * diag; diag > 0 && std::isfinite(diag) && d <= 4 * diag; d *= 8) {
    const std::vector<FacetGap> found = search.within(d);
    if (!found.empty()) {
      g.has_closest = true;
      g.closest = found.front();
      break;
    }
  }
  g.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return g;
}

struct NearContactSearch::Impl {
  Impl(const Plc& plc, double tolerance) : search(plc, false), tol(tolerance) {
    // Candidates a little beyond the tolerance: the double distances within `margin` of it (far
    // more than their rounding error, relative to the coordinates' size) are decided exactly.
    double size = 0;
    for (const Vec3& p : plc.points) size = std::max({size, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    margin = 1e-6 * tolerance + 1e-12 * size;
  }
  GapSearch search;
  double tol, margin = 0;
};

NearContactSearch::NearContactSearch(const Plc& plc, double tol)
    : impl_(tol > 0 ? std::make_unique<Impl>(plc, tol) : nullptr) {}
NearContactSearch::~NearContactSearch() = default;

double NearContactSearch::grow() const { return impl_ ? 0.5 * (impl_->tol + impl_->margin) : 0.0; }

std::optional<FacetGap> NearContactSearch::candidate(Index ta, Index tb) const {
  if (!impl_) return std::nullopt;
  return impl_->search.gap(ta, tb, impl_->tol + impl_->margin);
}

std::vector<FacetGap> NearContactSearch::decide(std::vector<FacetGap> candidates) const {
  std::vector<FacetGap> out;
  if (!impl_) return out;
  GapSearch::sort_gaps(candidates);
  const double tol = impl_->tol, margin = impl_->margin;
  for (const FacetGap& g : candidates) {
    const Tri A = impl_->search.tri(g.tri_a), B = impl_->search.tri(g.tri_b);
    if (CGAL::do_intersect(QK::Triangle_3(q(A[0]), q(A[1]), q(A[2])),
                           QK::Triangle_3(q(B[0]), q(B[1]), q(B[2]))))
      continue;  // they meet: an intersection or a T-junction, which the check reports
    const bool close = std::abs(g.gap_m - tol) <= margin ? compare_gap_exactly(A, B, tol) < 0 : g.gap_m < tol;
    if (close) out.push_back(g);
  }
  return out;
}

std::vector<FacetGap> near_contacts(const Plc& plc, double tol) {
  if (!(tol > 0)) return {};
  const NearContactSearch s(plc, tol);
  return s.decide(GapSearch(plc).within(tol + s.impl_->margin));
}

}  // namespace sbrm
