#include "solver/wells.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include "core/error.hpp"

namespace sbrm {

const char* to_string(WellModel m) { return m == WellModel::Dirichlet ? "dirichlet" : "peaceman"; }
const char* to_string(WellControl c) { return c == WellControl::Rate ? "rate" : "pressure"; }

namespace {

// Whether x lies in the tet (closed, with a relative slack for rounding).
bool in_tet(const TetMesh& m, Index t, const Vec3& x) {
  const auto& v = m.tets[t];
  const Vec3 &a = m.points[v[0]], &b = m.points[v[1]], &c = m.points[v[2]], &d = m.points[v[3]];
  const double vol = tet_volume(a, b, c, d);
  if (!(std::abs(vol) > 0)) return false;
  const double eps = -1e-9 * std::abs(vol);
  const double s = vol > 0 ? 1.0 : -1.0;
  return s * tet_volume(x, b, c, d) >= eps && s * tet_volume(a, x, c, d) >= eps &&
         s * tet_volume(a, b, x, d) >= eps && s * tet_volume(a, b, c, x) >= eps;
}

// Whether the segment between two consecutive well nodes runs inside the model: its midpoint lies
// in a tet around either node or around their neighbours. Where a trajectory leaves the model
// and re-enters it, the two nodes either side of the gap fail this.
bool segment_inside(const TetMesh& m, const DualMesh& d, Index a, Index b) {
  const Vec3 mid = 0.5 * (m.points[a] + m.points[b]);
  for (Index n : {a, b}) {
    for (Index t : d.node_tets.row(n))
      if (in_tet(m, t, mid)) return true;
    for (Index k : d.node_nodes.row(n))
      for (Index t : d.node_tets.row(k))
        if (in_tet(m, t, mid)) return true;
  }
  return false;
}

Vec3 unit(const Vec3& v) {
  const double n = norm(v);
  return n > 0 ? (1.0 / n) * v : Vec3{0, 0, 1};
}

}  // namespace

void peaceman_index(const TetMesh& m, const DualMesh& d, const Permeability& k,
                    const std::vector<double>& trans, FlowWell& w) {
  const size_t n = w.nodes.size();
  w.index.assign(n, 0.0);
  w.r_o.assign(n, 0.0);
  w.length.assign(n, 0.0);
  if (n == 0) return;
  // The well's length inside each control volume (half of each segment to a neighbouring well
  // node) and its direction there.
  std::vector<Vec3> dir(n);
  for (size_t s = 0; s + 1 < n; ++s) {
    const Index a = w.nodes[s], b = w.nodes[s + 1];
    if (a == b || !segment_inside(m, d, a, b)) continue;
    const Vec3 seg = m.points[b] - m.points[a];
    const double len = norm(seg);
    w.length[s] += 0.5 * len;
    w.length[s + 1] += 0.5 * len;
    dir[s] += seg;
    dir[s + 1] += seg;
  }
  std::unordered_map<Index, size_t> local;
  for (size_t s = 0; s < n; ++s) local.emplace(w.nodes[s], s);
  // Per node: the plane normal to the well (basis e1, e2), K restricted to it, its k.
  struct Plane {
    Vec3 d, e1, e2;
    double k11 = 0, k12 = 0, k22 = 0, k = 0;
  };
  std::vector<Plane> pl(n);
  for (size_t s = 0; s < n; ++s) {
    Plane& p = pl[s];
    p.d = unit(dir[s]);
    const Vec3 a = std::abs(p.d.x) < 0.6 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    p.e1 = unit(cross(p.d, a));
    p.e2 = cross(p.d, p.e1);
    double vsum = 0, k11 = 0, k12 = 0, k22 = 0;
    for (Index t : d.node_tets.row(w.nodes[s])) {
      const auto& v = m.tets[t];
      const double vol = std::abs(tet_volume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]));
      const double kh = k.kh[t], kv = k.kv[t];
      auto kk = [&](const Vec3& x, const Vec3& y) { return kh * (x.x * y.x + x.y * y.y) + kv * x.z * y.z; };
      k11 += vol * kk(p.e1, p.e1);
      k12 += vol * kk(p.e1, p.e2);
      k22 += vol * kk(p.e2, p.e2);
      vsum += vol;
    }
    p.k11 = k11 / vsum;
    p.k12 = k12 / vsum;
    p.k22 = k22 / vsum;
    p.k = std::sqrt(p.k11 * p.k22 - p.k12 * p.k12);
    if (w.length[s] == 0) w.length[s] = std::cbrt(d.cv_volume[w.nodes[s]]);  // a lone node
  }
  // sum_j T_ij and sum_j T_ij ln r_j over the neighbours off the well.
  std::vector<double> tsum(n, 0.0), tlog(n, 0.0);
  for (size_t e = 0; e < d.edges.size(); ++e) {
    for (int side = 0; side < 2; ++side) {
      const auto it = local.find(d.edges[e][side]);
      if (it == local.end()) continue;
      const Index other = d.edges[e][1 - side];
      if (local.count(other)) continue;  // on the line source
      const size_t s = it->second;
      const Plane& p = pl[s];
      const Vec3 dx = m.points[other] - m.points[w.nodes[s]];
      const double a1 = dot(dx, p.e1), a2 = dot(dx, p.e2), ax = dot(dx, p.d);
      // The radial picture holds beside the well, not beyond its ends: at an end node, the
      // neighbours more than 45 degrees past the plane normal to the well see the tip (spherical
      // flow), and a neighbour on the axis (r ~ 0) is no part of a line source. Both are left out.
      const double perp = std::hypot(a1, a2);
      const bool beyond = (s == 0 && ax < -perp) || (s + 1 == n && ax > perp);
      if (beyond || perp <= 1e-3 * norm(dx)) continue;
      const double det = p.k11 * p.k22 - p.k12 * p.k12;
      const double r2 = p.k * (p.k22 * a1 * a1 - 2 * p.k12 * a1 * a2 + p.k11 * a2 * a2) / det;
      if (!(r2 > 0)) continue;
      tsum[s] += trans[e];
      tlog[s] += trans[e] * 0.5 * std::log(r2);
    }
  }
  for (size_t s = 0; s < n; ++s) {
    const Vec3& x = m.points[w.nodes[s]];
    const double two_pi_kl = 2 * std::numbers::pi * pl[s].k * w.length[s];
    if (!(tsum[s] > 0))
      throw InvalidInput(fmt::format(
          "well '{}': node {} at ({:g}, {:g}, {:g}) has no positive transmissibility to nodes off the well; "
          "expected a well node inside the mesh with neighbours around the well",
          w.name, w.nodes[s], x.x, x.y, x.z));
    // r_o in the isotropic coordinates, then back: a circle of radius r there is an ellipse here, of
    // the same flow as a circle of radius r / ((a + 1/a) / 2), a = (k_2 / k_1)^(1/4) the
    // principal values of K_perp (Peaceman 1983).
    const Plane& p = pl[s];
    const double mean = 0.5 * (p.k11 + p.k22), dev = std::hypot(0.5 * (p.k11 - p.k22), p.k12);
    const double a = std::pow((mean + dev) / (mean - dev), 0.25);
    w.r_o[s] = std::exp((tlog[s] - two_pi_kl) / tsum[s]) / (0.5 * (a + 1 / a));
    const double denom = std::log(w.r_o[s] / w.radius) + w.skin;
    if (!(denom > 0))
      throw InvalidInput(fmt::format(
          "well '{}': at node {} ({:g}, {:g}, {:g}) the equivalent radius r_o = {:.4g} m and the skin {:g} "
          "give ln(r_o / r_w) + skin = {:.4g} <= 0 with the well radius r_w = {:g} m; expected a well "
          "radius below r_o exp(skin) (a smaller radius, a larger skin, or a coarser mesh at the well)",
          w.name, w.nodes[s], x.x, x.y, x.z, w.r_o[s], w.skin, denom, w.radius));
    w.index[s] = two_pi_kl / denom;
  }
}

}  // namespace sbrm
