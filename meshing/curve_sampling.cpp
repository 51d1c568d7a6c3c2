#include "meshing/curve_sampling.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/union_find.hpp"

namespace sbrm {

size_t CurveSampling::num_points() const {
  size_t n = 0;
  for (const auto& c : curves) n += c.points.size();
  return n;
}

CurveSampling sample_curves(const Model& m) {
  const size_t nc = m.curves.size();
  UnionFind uf(nc);
  for (const auto& p : m.patches) {
    uf.unite(p.curves[kEdgeV0], p.curves[kEdgeV1]);
    uf.unite(p.curves[kEdgeU0], p.curves[kEdgeU1]);
  }
  // Counts fixed by patch grids, with who fixed them for the error message.
  struct Fixed {
    int count = 0;
    Index patch = kNone;
    Index curve = kNone;
    const char* axis = "";
  };
  std::vector<Fixed> fixed(nc);
  std::vector<Diagnostic> diags;
  for (size_t pi = 0; pi < m.patches.size(); ++pi) {
    const auto& p = m.patches[pi];
    if (!p.grid) continue;
    for (int e = 0; e < 4; ++e) {
      const int count = e < 2 ? (*p.grid)[0] : (*p.grid)[1];
      const Index root = uf.find(p.curves[e]);
      Fixed& f = fixed[root];
      if (f.count == 0) {
        f = {count, static_cast<Index>(pi), p.curves[e], e < 2 ? "nu" : "nv"};
      } else if (f.count != count) {
        const auto& q = m.patches[f.patch];
        diags.push_back(
            {p.where, fmt::format("patch '{}'", p.name),
             fmt::format("grid puts {} points ({}) on curve '{}', but patch '{}' puts {} points ({}) "
                         "on curve '{}'; these curves must carry the same number of points (opposite "
                         "edges of a patch and curves shared by patches are sampled alike): make the "
                         "two grids agree",
                         count, e < 2 ? "nu" : "nv", m.curves[p.curves[e]].name, q.name, f.count, f.axis,
                         m.curves[f.curve].name)});
      }
    }
  }
  if (!diags.empty()) throw InvalidInput(std::move(diags));
  const double h = m.edge_length();
  std::vector<int> count(nc, 2);
  for (size_t c = 0; c < nc; ++c) {
    const int by_length = static_cast<int>(std::ceil(m.curves[c].curve.length() / h * (1 - 1e-12))) + 1;
    Index r = uf.find(static_cast<Index>(c));
    count[r] = std::max({count[r], by_length, 2});
  }
  // Curve ends that meet (within the tolerance) become one point, bit for bit: the first end
  // seen is the representative of every end within the tolerance of it.
  std::vector<Vec3> ends;
  auto snap = [&](const Vec3& p) {
    for (const Vec3& e : ends)
      if (distance(e, p) <= m.mesh.tolerance) return e;
    ends.push_back(p);
    return p;
  };
  CurveSampling s;
  s.curves.resize(nc);
  s.count_class.resize(nc);
  for (size_t c = 0; c < nc; ++c) {
    const Index r = uf.find(static_cast<Index>(c));
    s.count_class[c] = r;
    const int n = fixed[r].count > 0 ? fixed[r].count : count[r];
    const NurbsCurve& curve = m.curves[c].curve;
    CurveSamples& cs = s.curves[c];
    if (m.mesh.sampling == CurveSamplingRule::ArcLength) {
      cs.u = curve.params_by_count(n);
    } else {
      cs.u.resize(n);
      for (int i = 0; i < n; ++i)
        cs.u[i] = i == 0 ? curve.u_min()
                         : (i == n - 1 ? curve.u_max()
                                       : curve.u_min() + (curve.u_max() - curve.u_min()) * i / (n - 1));
    }
    cs.points.resize(n);
    for (int i = 0; i < n; ++i) cs.points[i] = curve.point(cs.u[i]);
    cs.points.front() = snap(curve.start());
    cs.points.back() = snap(curve.end());
  }
  return s;
}

std::array<EdgeSamples, 4> patch_edge_samples(const Model& m, const CurveSampling& s, Index patch) {
  const PatchDef& p = m.patches[patch];
  std::array<EdgeSamples, 4> e;
  for (int k = 0; k < 4; ++k) {
    const CurveSamples& cs = s.curves[p.curves[k]];
    const size_t n = cs.u.size();
    e[k].t.resize(n);
    e[k].points.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const size_t src = p.patch.reversed(k) ? n - 1 - i : i;
      e[k].points[i] = cs.points[src];
      e[k].t[i] = p.patch.patch_param(k, cs.u[src]);
    }
    e[k].t.front() = 0.0;
    e[k].t.back() = 1.0;
  }
  return e;
}

StructuredGrid patch_grid(const Model& m, const CurveSampling& s, Index patch) {
  const PatchDef& p = m.patches[patch];
  const std::array<EdgeSamples, 4> edges = patch_edge_samples(m, s, patch);
  StructuredGrid g = p.patch.grid(edges);
  if (!p.within) return g;
  // A part of a curved patch: the boundary stays the curves' samples, bit for bit; the interior is
  // the parent surface at the discrete Coons patch of the boundary samples' parent (u, v).
  const PatchWithin& w = *p.within;
  std::array<EdgeSamples, 4> uv;
  for (int k = 0; k < 4; ++k) {
    const CurveSamples& cs = s.curves[p.curves[k]];
    const size_t n = cs.u.size();
    uv[k].t = edges[k].t;
    uv[k].points.resize(n);
    for (size_t i = 0; i < n; ++i) {
      const size_t src = p.patch.reversed(k) ? n - 1 - i : i;
      std::array<double, 2> at = w.uv_at(k, cs.u[src]);
      if (w.project[k]) {
        const auto pr = w.surface.closest_point(cs.points[src], at[0], at[1]);
        at = {pr.u, pr.v};
      }
      uv[k].points[i] = {at[0], at[1], 0};
    }
  }
  const StructuredGrid in_uv = p.patch.grid(uv);
  for (int j = 1; j + 1 < g.nv; ++j)
    for (int i = 1; i + 1 < g.nu; ++i) {
      const Vec3& q = in_uv.at(i, j);
      g.points[i + static_cast<size_t>(g.nu) * j] = w.surface.point(q.x, q.y);
    }
  return g;
}

}  // namespace sbrm
