// The crossing of two patches, at least one curved (intersections_curved.hpp). CGAL (Epeck,
// box_intersection_d) stays inside this file.

#include "meshing/intersections_curved.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "core/nurbs_fit.hpp"

namespace sbrm::detail {
namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using EPoint = K::Point_3;
using ETriangle = K::Triangle_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, Index>;

// The points of a derived curve start this fraction of the edge length apart (a 500 m curve at
// 50 m: 160 Newton solves) and are halved until the cubic through them is within a hundredth of
// mesh.tolerance of both surfaces.
constexpr double kFitSpacing = 1.0 / 16;

std::string fmt_point(const Vec3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x, p.y, p.z); }

// A patch sampled on a uniform parameter grid, as triangles.
struct Soup {
  int nu = 0, nv = 0;
  std::vector<Vec3> points;
  std::vector<std::array<double, 2>> uv;
  std::vector<EPoint> exact;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<char> skip;  // per triangle: it touches a curve or a corner shared with the other patch
};

int samples_along(const NurbsCurve& a, const NurbsCurve& b, double h) {
  const double len = std::max(a.length(), b.length());
  return std::clamp(static_cast<int>(std::ceil(len / (0.25 * h))) + 1, 9, 97);
}

Soup sample(const Model& m, Index p) {
  const CoonsPatch& s = m.patches[p].patch;
  Soup soup;
  const double h = m.edge_length();
  soup.nu = samples_along(s.curve(kEdgeV0), s.curve(kEdgeV1), h);
  soup.nv = samples_along(s.curve(kEdgeU0), s.curve(kEdgeU1), h);
  const StructuredGrid g = s.grid(soup.nu, soup.nv);
  soup.points = g.points;
  for (int j = 0; j < soup.nv; ++j)
    for (int i = 0; i < soup.nu; ++i)
      soup.uv.push_back({i == soup.nu - 1 ? 1.0 : static_cast<double>(i) / (soup.nu - 1),
                         j == soup.nv - 1 ? 1.0 : static_cast<double>(j) / (soup.nv - 1)});
  for (const Vec3& q : soup.points) soup.exact.emplace_back(q.x, q.y, q.z);
  for (int j = 0; j + 1 < soup.nv; ++j)
    for (int i = 0; i + 1 < soup.nu; ++i) {
      const Index a = i + soup.nu * j, b = a + 1, c = a + soup.nu, d = c + 1;
      soup.triangles.push_back({a, b, d});
      soup.triangles.push_back({a, d, c});
    }
  return soup;
}

// Marks the triangles of `soup` (patch p) that touch a curve patch q also has, or a corner of q.
void mark_shared(const Model& m, Index p, Index q, Soup& soup) {
  const PatchDef& pd = m.patches[p];
  const PatchDef& qd = m.patches[q];
  std::vector<char> near(soup.points.size(), 0);
  auto row = [&](int e) {
    for (int k = 0; k < (e < 2 ? soup.nu : soup.nv); ++k) {
      const int i = e < 2 ? k : (e == kEdgeU0 ? 0 : soup.nu - 1);
      const int j = e < 2 ? (e == kEdgeV0 ? 0 : soup.nv - 1) : k;
      near[i + static_cast<size_t>(soup.nu) * j] = 1;
    }
  };
  for (int e = 0; e < 4; ++e)
    if (std::find(qd.curves.begin(), qd.curves.end(), pd.curves[e]) != qd.curves.end()) row(e);
  const std::array<Index, 4> corner_index = {0, soup.nu - 1, soup.nu * (soup.nv - 1), soup.nu * soup.nv - 1};
  for (int c = 0; c < 4; ++c)
    for (int d = 0; d < 4; ++d)
      if (distance(pd.patch.corner(c), qd.patch.corner(d)) <= m.mesh.tolerance) near[corner_index[c]] = 1;
  soup.skip.assign(soup.triangles.size(), 0);
  for (size_t t = 0; t < soup.triangles.size(); ++t)
    for (Index v : soup.triangles[t]) soup.skip[t] |= near[v];
}

// (u, v) of a point in triangle t of the soup, from its barycentric coordinates.
std::array<double, 2> uv_in(const Soup& s, Index t, const Vec3& p) {
  const auto& tri = s.triangles[t];
  const Vec3 a = s.points[tri[0]], e1 = s.points[tri[1]] - a, e2 = s.points[tri[2]] - a, r = p - a;
  const double d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2), r1 = dot(r, e1), r2 = dot(r, e2);
  const double det = d11 * d22 - d12 * d12;
  const double l1 = det > 0 ? (d22 * r1 - d12 * r2) / det : 0, l2 = det > 0 ? (d11 * r2 - d12 * r1) / det : 0;
  const auto& u0 = s.uv[tri[0]];
  const auto& u1 = s.uv[tri[1]];
  const auto& u2 = s.uv[tri[2]];
  return {std::clamp(u0[0] + l1 * (u1[0] - u0[0]) + l2 * (u2[0] - u0[0]), 0.0, 1.0),
          std::clamp(u0[1] + l1 * (u1[1] - u0[1]) + l2 * (u2[1] - u0[1]), 0.0, 1.0)};
}

// The patch edge a parameter point lies on (-1 for none, -2 for a corner).
int edge_at(const std::array<double, 2>& uv) {
  constexpr double kOn = 1e-9;
  const bool u0 = uv[0] <= kOn, u1 = uv[0] >= 1 - kOn, v0 = uv[1] <= kOn, v1 = uv[1] >= 1 - kOn;
  if ((u0 || u1) && (v0 || v1)) return -2;
  if (v0) return kEdgeV0;
  if (v1) return kEdgeV1;
  if (u0) return kEdgeU0;
  if (u1) return kEdgeU1;
  return -1;
}

// p with each coordinate in which all the curve's control points agree set to that value: a curve
// on a box side lies on its plane, but its points, sums of basis functions times the control
// points, miss x = 1000 by an ulp (sum N_i = 1 up to rounding); a crossing's end on that curve is
// put on the plane exactly.
Vec3 on_planes_of(const NurbsCurve& c, Vec3 p) {
  const auto& cp = c.control_points();
  for (int k = 0; k < 3; ++k)
    if (std::all_of(cp.begin(), cp.end(), [&](const Vec3& q) { return q[k] == cp.front()[k]; }))
      p[k] = cp.front()[k];
  return p;
}

// Solves the n x n system a x = b (n <= 4) by Gaussian elimination with partial pivoting; false
// when it is singular.
template <int N>
bool solve(std::array<std::array<double, N>, N> a, std::array<double, N> b, std::array<double, N>& x) {
  for (int c = 0; c < N; ++c) {
    int piv = c;
    for (int r = c + 1; r < N; ++r)
      if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
    if (!(std::abs(a[piv][c]) > 0)) return false;
    std::swap(a[c], a[piv]);
    std::swap(b[c], b[piv]);
    for (int r = c + 1; r < N; ++r) {
      const double f = a[r][c] / a[c][c];
      for (int k = c; k < N; ++k) a[r][k] -= f * a[c][k];
      b[r] -= f * b[c];
    }
  }
  for (int r = N - 1; r >= 0; --r) {
    double s = b[r];
    for (int k = r + 1; k < N; ++k) s -= a[r][k] * x[k];
    x[r] = s / a[r][r];
  }
  return true;
}

// A point on both smooth surfaces in the plane through p0 across direction d: Newton's method on
// (A(u,v) - B(s,t), (A(u,v) - p0) . d) = 0. False when it does not converge.
bool refine_point(const CoonsPatch& A, const CoonsPatch& B, const Vec3& p0, const Vec3& d,
                  std::array<double, 2>& ua, std::array<double, 2>& ub, double tol) {
  for (int it = 0; it < 40; ++it) {
    const auto fa = A.derivatives(ua[0], ua[1]);
    const auto fb = B.derivatives(ub[0], ub[1]);
    const Vec3 r = fa[0] - fb[0];
    const double c = dot(fa[0] - p0, d);
    std::array<std::array<double, 4>, 4> J{};
    for (int k = 0; k < 3; ++k) J[k] = {fa[1][k], fa[2][k], -fb[1][k], -fb[2][k]};
    J[3] = {dot(fa[1], d), dot(fa[2], d), 0, 0};
    std::array<double, 4> x{};
    if (!solve<4>(J, {-r.x, -r.y, -r.z, -c}, x)) return false;
    ua = {std::clamp(ua[0] + x[0], 0.0, 1.0), std::clamp(ua[1] + x[1], 0.0, 1.0)};
    ub = {std::clamp(ub[0] + x[2], 0.0, 1.0), std::clamp(ub[1] + x[3], 0.0, 1.0)};
    if (std::abs(x[0]) + std::abs(x[1]) + std::abs(x[2]) + std::abs(x[3]) < 1e-14) break;
  }
  return distance(A.point(ua[0], ua[1]), B.point(ub[0], ub[1])) <= tol;
}

// The patch parameter along edge e at (u, v) (the inverse of edge_uv, core/coons_patch.hpp).
double along(int e, const std::array<double, 2>& uv) { return e < 2 ? uv[0] : uv[1]; }

// Where edge ea of A meets edge eb of B: Gauss-Newton on |A_ea(s) - B_eb(t)|^2 from (s, t).
double refine_end(const CoonsPatch& A, int ea, const CoonsPatch& B, int eb, double& s, double& t) {
  for (int it = 0; it < 40; ++it) {
    const auto fa = A.derivatives(edge_uv(ea, s)[0], edge_uv(ea, s)[1]);
    const auto fb = B.derivatives(edge_uv(eb, t)[0], edge_uv(eb, t)[1]);
    const Vec3 da = ea < 2 ? fa[1] : fa[2], db = eb < 2 ? fb[1] : fb[2];
    const Vec3 r = fa[0] - fb[0];
    // Normal equations of [da, -db] x = -r.
    std::array<std::array<double, 2>, 2> n = {{{dot(da, da), -dot(da, db)}, {-dot(da, db), dot(db, db)}}};
    std::array<double, 2> x{};
    if (!solve<2>(n, {-dot(da, r), dot(db, r)}, x)) break;
    s = std::clamp(s + x[0], 0.0, 1.0);
    t = std::clamp(t + x[1], 0.0, 1.0);
    if (std::abs(x[0]) + std::abs(x[1]) < 1e-15) break;
  }
  return distance(A.edge_point(ea, s), B.edge_point(eb, t));
}

class Crosser {
 public:
  Crosser(const Model& m, Index a, Index b, std::vector<Diagnostic>& problems)
      : m_(m), a_(a), b_(b), A_(m.patches[a].patch), B_(m.patches[b].patch), problems_(problems) {}

  std::vector<SurfaceCrossing> run() {
    sa_ = sample(m_, a_);
    sb_ = sample(m_, b_);
    mark_shared(m_, a_, b_, sa_);
    mark_shared(m_, b_, a_, sb_);
    if (!intersect_soups()) return {};
    std::vector<SurfaceCrossing> out;
    for (auto& chain : chains())
      if (auto c = crossing(std::move(chain))) out.push_back(std::move(*c));
    return out;
  }

 private:
  const Model& m_;
  Index a_, b_;
  const CoonsPatch &A_, &B_;
  std::vector<Diagnostic>& problems_;
  Soup sa_, sb_;
  // The exact intersection: points (by exact equality) and segments between them.
  std::map<EPoint, Index, K::Less_xyz_3> point_index_;
  std::vector<EPoint> points_;
  struct Segment {
    std::array<Index, 2> p;
    Index ta, tb;
  };
  std::vector<Segment> segments_;

  std::string pair_name() const {
    return fmt::format("patches '{}' and '{}'", m_.patches[a_].name, m_.patches[b_].name);
  }
  void problem(const std::string& message) {
    problems_.push_back({m_.patches[b_].where, pair_name(), message});
  }
  Index point_id(const EPoint& p) {
    auto [it, fresh] = point_index_.try_emplace(p, static_cast<Index>(points_.size()));
    if (fresh) points_.push_back(p);
    return it->second;
  }
  static Vec3 rounded(const EPoint& p) {
    return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  }

  bool intersect_soups() {
    auto boxes = [](const Soup& s) {
      std::vector<Box> v;
      for (size_t t = 0; t < s.triangles.size(); ++t) {
        if (s.skip[t]) continue;
        const auto& tr = s.triangles[t];
        const auto bb = s.exact[tr[0]].bbox() + s.exact[tr[1]].bbox() + s.exact[tr[2]].bbox();
        v.emplace_back(bb, static_cast<Index>(t));
      }
      return v;
    };
    std::vector<Box> ba = boxes(sa_), bb = boxes(sb_);
    std::vector<std::pair<Index, Index>> candidates;
    CGAL::box_intersection_d(ba.begin(), ba.end(), bb.begin(), bb.end(), [&](const Box& x, const Box& y) {
      candidates.emplace_back(x.info(), y.info());
    });
    std::sort(candidates.begin(), candidates.end());  // the same order whatever the box order
    std::map<std::pair<Index, Index>, size_t> seen;
    for (const auto& [ta, tb] : candidates) {
      const auto& x = sa_.triangles[ta];
      const auto& y = sb_.triangles[tb];
      const ETriangle tx(sa_.exact[x[0]], sa_.exact[x[1]], sa_.exact[x[2]]);
      const ETriangle ty(sb_.exact[y[0]], sb_.exact[y[1]], sb_.exact[y[2]]);
      if (!CGAL::do_intersect(tx, ty)) continue;
      const auto r = CGAL::intersection(tx, ty);
      if (!r) continue;
      if (const auto* s = boost::get<K::Segment_3>(&*r)) {
        std::array<Index, 2> p = {point_id(s->source()), point_id(s->target())};
        if (p[0] > p[1]) std::swap(p[0], p[1]);
        if (seen.try_emplace({p[0], p[1]}, segments_.size()).second) segments_.push_back({p, ta, tb});
      } else if (boost::get<K::Point_3>(&*r) == nullptr) {
        const Vec3 at = rounded(tx.vertex(0));
        problem(fmt::format(
            "'{}' and '{}' overlap (they lie in one plane) near {}; surfaces may cross or meet along a "
            "curve, not share an area: move one, or let them share a curve",
            m_.patches[a_].name, m_.patches[b_].name, fmt_point(at)));
        return false;
      }
    }
    return true;
  }

  // The segments chained into polylines (point indices), each from one end to the other.
  std::vector<std::vector<Index>> chains() {
    std::vector<std::vector<size_t>> at(points_.size());
    for (size_t s = 0; s < segments_.size(); ++s)
      for (Index p : segments_[s].p) at[p].push_back(s);
    for (size_t p = 0; p < at.size(); ++p)
      if (at[p].size() > 2) {
        problem(fmt::format(
            "'{}' and '{}' cross along curves that branch at {}; sbrm cuts a pair of patches along one "
            "curve from edge to edge so far: draw the intersection curves by hand",
            m_.patches[a_].name, m_.patches[b_].name, fmt_point(rounded(points_[p]))));
        return {};
      }
    std::vector<char> used(segments_.size(), 0);
    std::vector<std::vector<Index>> out;
    auto walk = [&](Index start) {
      std::vector<Index> chain{start};
      Index p = start;
      for (;;) {
        size_t next = SIZE_MAX;
        for (size_t s : at[p])
          if (!used[s]) next = s;
        if (next == SIZE_MAX) break;
        used[next] = 1;
        p = segments_[next].p[0] == p ? segments_[next].p[1] : segments_[next].p[0];
        chain.push_back(p);
      }
      return chain;
    };
    for (size_t p = 0; p < at.size(); ++p)
      if (at[p].size() == 1 && !used[at[p][0]]) out.push_back(walk(static_cast<Index>(p)));
    for (size_t s = 0; s < segments_.size(); ++s)
      if (!used[s]) {
        problem(fmt::format(
            "'{}' and '{}' cross along a closed curve through {}; sbrm cuts patches along curves from "
            "edge to edge so far: split one patch by hand so that the crossing runs from edge to edge",
            m_.patches[a_].name, m_.patches[b_].name, fmt_point(rounded(points_[segments_[s].p[0]]))));
        return {};
      }
    return out;
  }

  // A segment incident to point p.
  const Segment& segment_at(Index p) const {
    for (const Segment& s : segments_)
      if (s.p[0] == p || s.p[1] == p) return s;
    return segments_.front();
  }

  std::optional<SurfaceCrossing> crossing(std::vector<Index> chain) {
    const double tol = m_.mesh.tolerance;
    // One direction whatever the order in which the segments came: from the smaller end (x, y, z).
    if (K::Less_xyz_3()(points_[chain.back()], points_[chain.front()]))
      std::reverse(chain.begin(), chain.end());
    std::vector<Vec3> poly;
    std::vector<std::array<double, 2>> ua, ub;
    for (Index p : chain) {
      const Vec3 x = rounded(points_[p]);
      const Segment& s = segment_at(p);
      poly.push_back(x);
      ua.push_back(uv_in(sa_, s.ta, x));
      ub.push_back(uv_in(sb_, s.tb, x));
    }
    SurfaceCrossing c;
    c.a = a_;
    c.b = b_;
    // The ends: where an edge of A meets an edge of B.
    for (int k = 0; k < 2; ++k) {
      const size_t i = k == 0 ? 0 : poly.size() - 1;
      const int ea = edge_at(ua[i]), eb = edge_at(ub[i]);
      if (ea == -2 || eb == -2) {
        problem(
            fmt::format("'{}' and '{}' cross through a corner of '{}' near {}; draw the intersection "
                        "curve by hand and split the patches along it (data/examples/crossing_pair.yaml)",
                        m_.patches[a_].name, m_.patches[b_].name, m_.patches[ea == -2 ? a_ : b_].name,
                        fmt_point(poly[i])));
        return std::nullopt;
      }
      if (ea < 0 || eb < 0) {
        const Index inside = ea < 0 ? a_ : b_;
        problem(fmt::format(
            "'{}' and '{}' cross along a curve that ends at {} inside '{}', not on an edge of both; "
            "sbrm cuts patches along curves that run from edge to edge of both so far: extend '{}' "
            "across '{}', or draw the intersection curve by hand",
            m_.patches[a_].name, m_.patches[b_].name, fmt_point(poly[i]), m_.patches[inside].name,
            m_.patches[inside == a_ ? b_ : a_].name, m_.patches[inside].name));
        return std::nullopt;
      }
      double s = along(ea, ua[i]), t = along(eb, ub[i]);
      const double gap = refine_end(A_, ea, B_, eb, s, t);
      if (gap > tol) {
        problem(fmt::format(
            "'{}' and '{}' cross along a curve whose end near {} lies on edge curve '{}' of '{}' and on "
            "'{}' of '{}', which pass {:.3g} m apart there (more than mesh.tolerance {} m); the ends of a "
            "crossing must be where the two patches' edge curves meet (on a box side, say)",
            m_.patches[a_].name, m_.patches[b_].name, fmt_point(poly[i]),
            m_.curves[m_.patches[a_].curves[ea]].name, m_.patches[a_].name,
            m_.curves[m_.patches[b_].curves[eb]].name, m_.patches[b_].name, gap, tol));
        return std::nullopt;
      }
      c.edge_a[k] = ea;
      c.edge_b[k] = eb;
      c.param_a[k] = A_.curve_param(ea, s);
      c.param_b[k] = B_.curve_param(eb, t);
      ua[i] = edge_uv(ea, s);
      ub[i] = edge_uv(eb, t);
      poly[i] = on_planes_of(A_.curve(ea), on_planes_of(B_.curve(eb), A_.edge_point(ea, s)));
    }
    // The derived curve: the cubic through points kFitSpacing edge lengths apart, halved until it
    // stays within a hundredth of mesh.tolerance of both surfaces (where the crossing bends at a
    // knot line of either patch, the cubic needs its points closer).
    const double h = m_.edge_length();
    for (double spacing = kFitSpacing * h;; spacing /= 2) {
      SurfaceCrossing trial = c;
      if (!resample(poly, ua, ub, trial, spacing)) return std::nullopt;
      fit(trial);
      if (trial.fit_error <= 0.01 * tol || spacing <= h / 1024) return trial;
    }
  }

  // Points kFitSpacing edge lengths apart along the polyline, each put on both surfaces.
  bool resample(const std::vector<Vec3>& poly, const std::vector<std::array<double, 2>>& ua,
                const std::vector<std::array<double, 2>>& ub, SurfaceCrossing& c, double spacing) {
    std::vector<double> at(poly.size(), 0);
    for (size_t i = 1; i < poly.size(); ++i) at[i] = at[i - 1] + distance(poly[i - 1], poly[i]);
    const double len = at.back();
    const int n = std::max(4, static_cast<int>(std::ceil(len / spacing))) + 1;
    const double tol = 1e-9 * std::max(1.0, len);
    c.points = {poly.front()};
    c.uv_a = {ua.front()};
    c.uv_b = {ub.front()};
    size_t seg = 0;
    for (int k = 1; k + 1 < n; ++k) {
      const double s = len * k / (n - 1);
      while (seg + 2 < poly.size() && at[seg + 1] < s) ++seg;
      const double w = at[seg + 1] > at[seg] ? (s - at[seg]) / (at[seg + 1] - at[seg]) : 0;
      const Vec3 p0 = (1 - w) * poly[seg] + w * poly[seg + 1];
      const Vec3 d = poly[seg + 1] - poly[seg];
      std::array<double, 2> pa = {(1 - w) * ua[seg][0] + w * ua[seg + 1][0],
                                  (1 - w) * ua[seg][1] + w * ua[seg + 1][1]};
      std::array<double, 2> pb = {(1 - w) * ub[seg][0] + w * ub[seg + 1][0],
                                  (1 - w) * ub[seg][1] + w * ub[seg + 1][1]};
      if (!refine_point(A_, B_, p0, d, pa, pb, tol)) {
        problem(fmt::format(
            "'{}' and '{}' meet near {} but do not cross there (Newton's method finds no point of a "
            "crossing curve: the surfaces touch or are tangent there); move one so that they cross "
            "clearly or stay apart",
            m_.patches[a_].name, m_.patches[b_].name, fmt_point(p0)));
        return false;
      }
      c.points.push_back(A_.point(pa[0], pa[1]));
      c.uv_a.push_back(pa);
      c.uv_b.push_back(pb);
      c.max_gap = std::max(c.max_gap, distance(c.points.back(), B_.point(pb[0], pb[1])));
    }
    c.points.push_back(poly.back());
    c.uv_a.push_back(ua.back());
    c.uv_b.push_back(ub.back());
    curve_parameters(c);
    return true;
  }

  // SurfaceCrossing::curve through the points at t, and its fit_error: the largest distance to the
  // two surfaces at the middle of every parameter interval (where an interpolant strays most).
  void fit(SurfaceCrossing& c) const {
    c.curve = interpolate_curve(c.points, std::min<int>(3, static_cast<int>(c.points.size()) - 1), c.t);
    c.fit_error = 0;
    for (size_t i = 1; i < c.t.size(); ++i) {
      const Vec3 p = c.curve.point(0.5 * (c.t[i - 1] + c.t[i]));
      const auto mid = [](const std::array<double, 2>& x, const std::array<double, 2>& y) {
        return std::array<double, 2>{0.5 * (x[0] + y[0]), 0.5 * (x[1] + y[1])};
      };
      const auto ga = mid(c.uv_a[i - 1], c.uv_a[i]), gb = mid(c.uv_b[i - 1], c.uv_b[i]);
      c.fit_error = std::max({c.fit_error, A_.closest_point(p, ga[0], ga[1]).distance,
                              B_.closest_point(p, gb[0], gb[1]).distance});
    }
  }

  // SurfaceCrossing::t, from A (the patch with the smaller name: curved_crossings orders them).
  static void curve_parameters(SurfaceCrossing& c) {
    const int k = c.edge_a[0] <= kEdgeV1 ? 1 : 0;  // cut from a v-edge to the other: along v
    const double w0 = c.uv_a.front()[k], w1 = c.uv_a.back()[k];
    c.t.resize(c.points.size());
    bool increasing = w1 != w0;
    for (size_t i = 0; i < c.points.size() && increasing; ++i) {
      c.t[i] = i == 0 ? 0.0 : (i + 1 == c.points.size() ? 1.0 : (c.uv_a[i][k] - w0) / (w1 - w0));
      increasing = i == 0 || c.t[i] > c.t[i - 1];
    }
    if (!increasing) c.t = fit_parameters(c.points, Parametrisation::Centripetal);
  }
};

}  // namespace

std::vector<SurfaceCrossing> curved_crossings(const Model& m, Index a, Index b,
                                              std::vector<Diagnostic>& problems) {
  // Computed with the patches in the order of their names, so that the order of the model's list
  // does not change a bit of the result.
  if (m.patches[b].name >= m.patches[a].name) return Crosser(m, a, b, problems).run();
  std::vector<SurfaceCrossing> out = Crosser(m, b, a, problems).run();
  for (SurfaceCrossing& c : out) {
    std::swap(c.a, c.b);
    std::swap(c.uv_a, c.uv_b);
    std::swap(c.edge_a, c.edge_b);
    std::swap(c.param_a, c.param_b);
  }
  return out;
}

BBox3 sampled_box(const Model& m, Index patch, double grow) {
  const StructuredGrid g = m.patches[patch].patch.grid(17, 17);
  BBox3 box{g.points[0], g.points[0]};
  for (const Vec3& p : g.points)
    for (int k = 0; k < 3; ++k) {
      box.min[k] = std::min(box.min[k], p[k]);
      box.max[k] = std::max(box.max[k], p[k]);
    }
  // The grid may miss the extremes between its samples: grow by a sixteenth of the extent.
  const Vec3 e = box.extent();
  for (int k = 0; k < 3; ++k) {
    const double g2 = grow + e[k] / 16;
    box.min[k] -= g2;
    box.max[k] += g2;
  }
  return box;
}

int side_of_surface(const CoonsPatch& s, const Vec3& p, double tolerance) {
  // Start from the closest point of a coarse grid.
  constexpr int n = 17;
  const StructuredGrid g = s.grid(n, n);
  size_t best = 0;
  for (size_t i = 1; i < g.points.size(); ++i)
    if (distance(g.points[i], p) < distance(g.points[best], p)) best = i;
  const double u0 = static_cast<double>(best % n) / (n - 1), v0 = static_cast<double>(best / n) / (n - 1);
  const auto pr = s.closest_point(p, u0, v0);
  if (pr.distance <= tolerance) return 0;
  const auto d = s.derivatives(pr.u, pr.v);
  const double side = dot(p - pr.point, cross(d[1], d[2]));
  return side > 0 ? 1 : (side < 0 ? -1 : 0);
}

}  // namespace sbrm::detail
