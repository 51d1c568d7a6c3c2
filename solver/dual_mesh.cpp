#include "solver/dual_mesh.hpp"

#include <algorithm>
#include <map>
#include <unordered_map>

#include "core/error.hpp"

namespace sbrm {

std::array<Vec3, 4> p1_gradients(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, double* volume) {
  const Vec3 p[4] = {a, b, c, d};
  const double v = tet_volume(a, b, c, d);
  if (volume) *volume = v;
  // grad N_i = -(outward area vector of the face opposite i) / (3 V).
  static constexpr int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  std::array<Vec3, 4> g;
  for (int i = 0; i < 4; ++i) {
    const Vec3 area = 0.5 * cross(p[F[i][1]] - p[F[i][0]], p[F[i][2]] - p[F[i][0]]);  // outward when v > 0
    g[i] = -area / (3 * v);
  }
  return g;
}

std::array<Vec3, 6> tet_dual_faces(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 p[4] = {a, b, c, d};
  const Vec3 centre = 0.25 * (a + b + c + d);
  std::array<Vec3, 6> s;
  for (int e = 0; e < 6; ++e) {
    const int i = kTetEdges[e][0], j = kTetEdges[e][1];
    int o[2], n = 0;
    for (int k = 0; k < 4; ++k)
      if (k != i && k != j) o[n++] = k;
    const Vec3 mid = 0.5 * (p[i] + p[j]);
    const Vec3 f1 = (p[i] + p[j] + p[o[0]]) / 3.0, f2 = (p[i] + p[j] + p[o[1]]) / 3.0;
    // The quadrilateral mid - f1 - centre - f2, as two triangles.
    Vec3 area = 0.5 * cross(f1 - mid, centre - mid) + 0.5 * cross(centre - mid, f2 - mid);
    if (dot(area, p[j] - p[i]) < 0) area = -area;
    s[e] = area;
  }
  return s;
}

namespace {

Csr build_csr(Index rows, const std::vector<std::pair<Index, Index>>& pairs) {
  Csr c;
  c.offsets.assign(rows + 1, 0);
  for (const auto& [r, v] : pairs) ++c.offsets[r + 1];
  for (Index r = 0; r < rows; ++r) c.offsets[r + 1] += c.offsets[r];
  c.cols.resize(pairs.size());
  std::vector<Index> fill(c.offsets.begin(), c.offsets.end() - 1);
  for (const auto& [r, v] : pairs) c.cols[fill[r]++] = v;
  return c;
}

}  // namespace

namespace {

// Elements surrounding nodes; nodes surrounding nodes and the unique edges (edges-from-points,
// appendix B): for each node, the neighbours from its tets, sorted and made unique.
void build_adjacency(const TetMesh& m, DualMesh& d) {
  const Index np = static_cast<Index>(m.points.size());
  const size_t nt = m.tets.size();
  {
    std::vector<std::pair<Index, Index>> pairs;
    pairs.reserve(4 * nt);
    for (size_t t = 0; t < nt; ++t)
      for (Index v : m.tets[t]) pairs.emplace_back(v, static_cast<Index>(t));
    d.node_tets = build_csr(np, pairs);
  }
  d.node_nodes.offsets.assign(np + 1, 0);
  std::vector<Index> nb;
  for (Index v = 0; v < np; ++v) {
    nb.clear();
    for (Index t : d.node_tets.row(v))
      for (Index w : m.tets[t])
        if (w != v) nb.push_back(w);
    std::sort(nb.begin(), nb.end());
    nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    d.node_nodes.cols.insert(d.node_nodes.cols.end(), nb.begin(), nb.end());
    d.node_nodes.offsets[v + 1] = static_cast<Index>(d.node_nodes.cols.size());
    for (Index w : nb)
      if (v < w) d.edges.push_back({v, w});
  }
}

// Per edge the dual-face vector area, per tet its edges, per node the control-volume volume.
void build_dual_faces(const TetMesh& m, DualMesh& d) {
  const Index np = static_cast<Index>(m.points.size());
  const size_t nt = m.tets.size();
  // Edge index of (v, w), v < w: position of w in v's row among neighbours > v.
  std::vector<Index> first_edge(np + 1, 0);
  for (const auto& e : d.edges) ++first_edge[e[0] + 1];
  for (Index v = 0; v < np; ++v) first_edge[v + 1] += first_edge[v];
  auto edge_of = [&](Index a, Index b) {
    if (a > b) std::swap(a, b);
    const auto row = d.node_nodes.row(a);
    const auto upper = std::upper_bound(row.begin(), row.end(), a);
    const auto it = std::lower_bound(upper, row.end(), b);
    return first_edge[a] + static_cast<Index>(it - upper);
  };
  d.edge_area.assign(d.edges.size(), Vec3{});
  d.cv_volume.assign(np, 0.0);
  d.tet_edges.resize(nt);
  for (size_t t = 0; t < nt; ++t) {
    const auto& v = m.tets[t];
    const Vec3 &a = m.points[v[0]], &b = m.points[v[1]], &c = m.points[v[2]], &dd = m.points[v[3]];
    const auto s = tet_dual_faces(a, b, c, dd);
    const double vol = tet_volume(a, b, c, dd);
    for (Index k : v) d.cv_volume[k] += 0.25 * vol;
    for (int e = 0; e < 6; ++e) {
      const Index i = v[kTetEdges[e][0]], j = v[kTetEdges[e][1]];
      const Index id = edge_of(i, j);
      d.tet_edges[t][e] = id;
      d.edge_area[id] += (i < j) ? s[e] : -s[e];
    }
  }
}

// A triangle by its sorted node indices.
struct FaceKey {
  Index a, b, c;
  bool operator==(const FaceKey& o) const { return a == o.a && b == o.b && c == o.c; }
};
struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    return std::hash<long long>()((static_cast<long long>(k.a) * 73856093LL) ^
                                  (static_cast<long long>(k.b) * 19349663LL) ^
                                  (static_cast<long long>(k.c) * 83492791LL));
  }
};
FaceKey face_key(Index x, Index y, Index z) {
  Index k[3] = {x, y, z};
  std::sort(k, k + 3);
  return FaceKey{k[0], k[1], k[2]};
}

// Boundary faces: tet faces that belong to one tet only; their surface from the mesh's faces.
// A third of each face's outward area goes to each of its nodes, per (node, surface).
std::vector<BoundaryArea> boundary_areas(const TetMesh& m) {
  std::unordered_map<FaceKey, int, FaceKeyHash> face_surface;
  face_surface.reserve(m.faces.size());
  for (size_t f = 0; f < m.faces.size(); ++f)
    face_surface[face_key(m.faces[f][0], m.faces[f][1], m.faces[f][2])] = m.face_surface[f];
  // face -> (tet-local: a, b, c outward, count)
  std::unordered_map<FaceKey, std::array<Index, 4>, FaceKeyHash> open;
  open.reserve(2 * m.tets.size());
  static constexpr int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (const auto& v : m.tets)
    for (const auto& f : F) {
      const FaceKey k = face_key(v[f[0]], v[f[1]], v[f[2]]);
      auto [it, fresh] = open.try_emplace(k, std::array<Index, 4>{v[f[0]], v[f[1]], v[f[2]], 1});
      if (!fresh) ++it->second[3];
    }
  std::vector<BoundaryArea> boundary;
  std::map<std::pair<Index, SurfaceId>, size_t> slot;  // (node, surface) -> index in boundary
  for (const auto& [k, f] : open) {
    if (f[3] != 1) continue;
    const Vec3 area =
        0.5 * cross(m.points[f[1]] - m.points[f[0]], m.points[f[2]] - m.points[f[0]]);  // outward
    auto it = face_surface.find(k);
    const SurfaceId s = it == face_surface.end() ? kNoSurface : it->second;
    for (int i = 0; i < 3; ++i) {
      auto [jt, fresh] = slot.try_emplace({f[i], s}, boundary.size());
      if (fresh) boundary.push_back({f[i], s, Vec3{}});
      boundary[jt->second].area += area / 3.0;
    }
  }
  std::sort(boundary.begin(), boundary.end(), [](const BoundaryArea& x, const BoundaryArea& y) {
    return x.node != y.node ? x.node < y.node : x.surface < y.surface;
  });
  return boundary;
}

}  // namespace

DualMesh build_dual_mesh(const TetMesh& m) {
  DualMesh d;
  build_adjacency(m, d);
  build_dual_faces(m, d);
  d.boundary = boundary_areas(m);
  return d;
}

}  // namespace sbrm
