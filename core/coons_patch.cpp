#include "core/coons_patch.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/error.hpp"

namespace sbrm {

const char* corner_name(int c) {
  static const char* names[4] = {"(u=0,v=0)", "(u=1,v=0)", "(u=0,v=1)", "(u=1,v=1)"};
  return names[c];
}

double PatchOrientation::max_gap() const { return *std::max_element(gap.begin(), gap.end()); }

namespace {
// End of a curve at patch parameter 0 (at_end = false) or 1, given its orientation.
Vec3 curve_end(const NurbsCurve& c, bool reversed, bool at_end) {
  return (at_end != reversed) ? c.end() : c.start();
}
// The two (edge, at_end) pairs meeting at each corner.
constexpr int kCornerEdges[4][2][2] = {
    {{kEdgeV0, 0}, {kEdgeU0, 0}},  // (0,0)
    {{kEdgeV0, 1}, {kEdgeU1, 0}},  // (1,0)
    {{kEdgeV1, 0}, {kEdgeU0, 1}},  // (0,1)
    {{kEdgeV1, 1}, {kEdgeU1, 1}},  // (1,1)
};
}  // namespace

PatchOrientation orient_patch(const std::array<const NurbsCurve*, 4>& c) {
  PatchOrientation best;
  double best_gap = -1;
  for (int mask = 0; mask < 8; ++mask) {
    PatchOrientation o;
    o.reversed = {false, (mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
    for (int k = 0; k < 4; ++k) {
      const auto& a = kCornerEdges[k][0];
      const auto& b = kCornerEdges[k][1];
      o.gap[k] =
          distance(curve_end(*c[a[0]], o.reversed[a[0]], a[1]), curve_end(*c[b[0]], o.reversed[b[0]], b[1]));
    }
    if (best_gap < 0 || o.max_gap() < best_gap) {
      best = o;
      best_gap = o.max_gap();
    }
  }
  return best;
}

CoonsPatch::CoonsPatch(std::array<NurbsCurve, 4> curves, double tolerance, std::array<std::string, 4> names)
    : curves_(std::move(curves)) {
  orient_ = orient_patch({&curves_[0], &curves_[1], &curves_[2], &curves_[3]});
  if (orient_.max_gap() > tolerance) {
    std::string msg = "the four curves do not meet at the patch corners:";
    for (int k = 0; k < 4; ++k) {
      if (orient_.gap[k] <= tolerance) continue;
      const auto& a = kCornerEdges[k][0];
      const auto& b = kCornerEdges[k][1];
      const Vec3 pa = curve_end(curves_[a[0]], orient_.reversed[a[0]], a[1]);
      const Vec3 pb = curve_end(curves_[b[0]], orient_.reversed[b[0]], b[1]);
      msg += fmt::format(
          " corner {}: '{}' ends at ({:g}, {:g}, {:g}) but '{}' at ({:g}, {:g}, {:g}), a gap of {:.6g} m;",
          corner_name(k), names[a[0]], pa.x, pa.y, pa.z, names[b[0]], pb.x, pb.y, pb.z, orient_.gap[k]);
    }
    msg += fmt::format(
        " expected gaps of at most {:g} m (mesh.tolerance). The curves are read in the "
        "order (v=0, v=1, u=0, u=1)",
        tolerance);
    throw InvalidInput(msg);
  }
  corners_[kCorner00] = edge_point(kEdgeV0, 0.0);
  corners_[kCorner10] = edge_point(kEdgeV0, 1.0);
  corners_[kCorner01] = edge_point(kEdgeV1, 0.0);
  corners_[kCorner11] = edge_point(kEdgeV1, 1.0);
}

double CoonsPatch::curve_param(int e, double t) const {
  const NurbsCurve& c = curves_[e];
  const double a = c.u_min(), b = c.u_max();
  if (orient_.reversed[e]) t = 1.0 - t;
  if (t <= 0) return a;
  if (t >= 1) return b;
  return a + t * (b - a);
}

double CoonsPatch::patch_param(int e, double u) const {
  const NurbsCurve& c = curves_[e];
  const double a = c.u_min(), b = c.u_max();
  double t = (u <= a) ? 0.0 : (u >= b ? 1.0 : (u - a) / (b - a));
  return orient_.reversed[e] ? 1.0 - t : t;
}

Vec3 CoonsPatch::edge_point(int e, double t) const {
  const NurbsCurve& c = curves_[e];
  const bool at_start = orient_.reversed[e] ? t >= 1 : t <= 0;
  const bool at_end = orient_.reversed[e] ? t <= 0 : t >= 1;
  if (at_start) return c.start();
  if (at_end) return c.end();
  return c.point(curve_param(e, t));
}

Vec3 CoonsPatch::point(double u, double v) const {
  if (v <= 0) return edge_point(kEdgeV0, u);
  if (v >= 1) return edge_point(kEdgeV1, u);
  if (u <= 0) return edge_point(kEdgeU0, v);
  if (u >= 1) return edge_point(kEdgeU1, v);
  const Vec3 b = edge_point(kEdgeV0, u), t = edge_point(kEdgeV1, u);
  const Vec3 l = edge_point(kEdgeU0, v), r = edge_point(kEdgeU1, v);
  return (1 - u) * l + u * r + (1 - v) * b + v * t -
         ((1 - u) * (1 - v) * corners_[kCorner00] + u * (1 - v) * corners_[kCorner10] +
          (1 - u) * v * corners_[kCorner01] + u * v * corners_[kCorner11]);
}

std::array<Vec3, 3> CoonsPatch::derivatives(double u, double v) const {
  u = std::clamp(u, 0.0, 1.0);
  v = std::clamp(v, 0.0, 1.0);
  // Each edge curve and its derivative with respect to the patch parameter.
  auto edge = [&](int e, double t) {
    const NurbsCurve& c = curves_[e];
    const auto d = c.derivatives(curve_param(e, t));
    const double scale = (orient_.reversed[e] ? -1.0 : 1.0) * (c.u_max() - c.u_min());
    return std::pair{d[0], scale * d[1]};
  };
  const auto [b, db] = edge(kEdgeV0, u);
  const auto [t, dt] = edge(kEdgeV1, u);
  const auto [l, dl] = edge(kEdgeU0, v);
  const auto [r, dr] = edge(kEdgeU1, v);
  const Vec3 &c00 = corners_[kCorner00], &c10 = corners_[kCorner10], &c01 = corners_[kCorner01],
             &c11 = corners_[kCorner11];
  const Vec3 fu = r - l + (1 - v) * db + v * dt - ((1 - v) * (c10 - c00) + v * (c11 - c01));
  const Vec3 fv = (1 - u) * dl + u * dr + t - b - ((1 - u) * (c01 - c00) + u * (c11 - c10));
  return {point(u, v), fu, fv};
}

CoonsPatch::Projection CoonsPatch::closest_point(const Vec3& p, double u0, double v0) const {
  double u = std::clamp(u0, 0.0, 1.0), v = std::clamp(v0, 0.0, 1.0);
  for (int it = 0; it < 50; ++it) {
    const auto d = derivatives(u, v);
    const Vec3 r = d[0] - p;
    // Normal equations of the linearised problem: [fu.fu fu.fv; fu.fv fv.fv] dx = -[fu.r; fv.r].
    const double a = dot(d[1], d[1]), b = dot(d[1], d[2]), c = dot(d[2], d[2]);
    const double g0 = dot(d[1], r), g1 = dot(d[2], r);
    const double det = a * c - b * b;
    if (!(det > 0)) break;
    const double du = -(c * g0 - b * g1) / det, dv = -(a * g1 - b * g0) / det;
    const double nu = std::clamp(u + du, 0.0, 1.0), nv = std::clamp(v + dv, 0.0, 1.0);
    const bool done = std::abs(nu - u) < 1e-15 && std::abs(nv - v) < 1e-15;
    u = nu;
    v = nv;
    if (done) break;
  }
  Projection pr;
  pr.u = u;
  pr.v = v;
  pr.point = point(u, v);
  pr.distance = distance(pr.point, p);
  return pr;
}

EdgeSamples CoonsPatch::uniform_samples(int e, int n) const {
  SBRM_REQUIRE(n >= 2, "an edge needs at least 2 samples, got " << n);
  EdgeSamples s;
  s.t.resize(n);
  s.points.resize(n);
  for (int i = 0; i < n; ++i) {
    s.t[i] = (i == n - 1) ? 1.0 : static_cast<double>(i) / (n - 1);
    s.points[i] = edge_point(e, s.t[i]);
  }
  return s;
}

StructuredGrid CoonsPatch::grid(int nu, int nv) const {
  return grid({uniform_samples(kEdgeV0, nu), uniform_samples(kEdgeV1, nu), uniform_samples(kEdgeU0, nv),
               uniform_samples(kEdgeU1, nv)});
}

StructuredGrid CoonsPatch::grid(const std::array<EdgeSamples, 4>& e) const {
  const int nu = static_cast<int>(e[kEdgeV0].points.size());
  const int nv = static_cast<int>(e[kEdgeU0].points.size());
  SBRM_REQUIRE(nu >= 2 && nv >= 2, "a patch grid needs at least 2 x 2 points, got " << nu << " x " << nv);
  SBRM_REQUIRE(static_cast<int>(e[kEdgeV1].points.size()) == nu,
               "opposite edges v=0 and v=1 need equal sample counts, got " << nu << " and "
                                                                           << e[kEdgeV1].points.size());
  SBRM_REQUIRE(static_cast<int>(e[kEdgeU1].points.size()) == nv,
               "opposite edges u=0 and u=1 need equal sample counts, got " << nv << " and "
                                                                           << e[kEdgeU1].points.size());
  for (int k = 0; k < 4; ++k)
    SBRM_REQUIRE(e[k].t.size() == e[k].points.size(), "edge " << k << ": t and points differ in size");
  StructuredGrid g;
  g.nu = nu;
  g.nv = nv;
  g.points.resize(static_cast<size_t>(nu) * nv);
  auto at = [&](int i, int j) -> Vec3& { return g.points[i + static_cast<size_t>(nu) * j]; };
  for (int i = 0; i < nu; ++i) {
    at(i, 0) = e[kEdgeV0].points[i];
    at(i, nv - 1) = e[kEdgeV1].points[i];
  }
  for (int j = 1; j + 1 < nv; ++j) {
    at(0, j) = e[kEdgeU0].points[j];
    at(nu - 1, j) = e[kEdgeU1].points[j];
  }
  const Vec3 c00 = e[kEdgeV0].points.front(), c10 = e[kEdgeV0].points.back();
  const Vec3 c01 = e[kEdgeV1].points.front(), c11 = e[kEdgeV1].points.back();
  const auto& tb = e[kEdgeV0].t;
  const auto& tt = e[kEdgeV1].t;
  const auto& tl = e[kEdgeU0].t;
  const auto& tr = e[kEdgeU1].t;
  for (int j = 1; j + 1 < nv; ++j) {
    const Vec3& l = e[kEdgeU0].points[j];
    const Vec3& r = e[kEdgeU1].points[j];
    for (int i = 1; i + 1 < nu; ++i) {
      // Blending coordinates (u, v) of node (i, j): where the u-line through the samples i of the
      // v-edges crosses the v-line through the samples j of the u-edges (one fixed-point step
      // from the averages; exact when opposite edges carry the same parameters).
      double u = 0.5 * (tb[i] + tt[i]);
      const double v = (1 - u) * tl[j] + u * tr[j];
      u = (1 - v) * tb[i] + v * tt[i];
      const Vec3& b = e[kEdgeV0].points[i];
      const Vec3& t = e[kEdgeV1].points[i];
      at(i, j) = (1 - u) * l + u * r + (1 - v) * b + v * t -
                 ((1 - u) * (1 - v) * c00 + u * (1 - v) * c10 + (1 - u) * v * c01 + u * v * c11);
    }
  }
  return g;
}

}  // namespace sbrm
