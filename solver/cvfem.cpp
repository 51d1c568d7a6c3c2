#include "solver/cvfem.hpp"

#include "core/error.hpp"

namespace sbrm {

namespace {
Vec3 apply_k(const Vec3& g, double kh, double kv) { return {kh * g.x, kh * g.y, kv * g.z}; }
}  // namespace

std::array<std::array<double, 4>, 4> galerkin_stiffness(const Vec3& a, const Vec3& b, const Vec3& c,
                                                        const Vec3& d, double kh, double kv) {
  double v = 0;
  const auto g = p1_gradients(a, b, c, d, &v);
  std::array<std::array<double, 4>, 4> s{};
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) s[i][j] = v * dot(g[i], apply_k(g[j], kh, kv));
  return s;
}

std::vector<double> edge_transmissibility(const TetMesh& m, const DualMesh& d, const Permeability& k,
                                          std::vector<std::array<std::array<double, 4>, 4>>* tet_coeffs) {
  SBRM_REQUIRE(k.kh.size() == m.tets.size() && k.kv.size() == m.tets.size(),
               "one permeability per tet is needed");
  std::vector<double> a(d.edges.size(), 0.0);
  if (tet_coeffs) tet_coeffs->resize(m.tets.size());
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const auto& v = m.tets[t];
    const Vec3 &p0 = m.points[v[0]], &p1 = m.points[v[1]], &p2 = m.points[v[2]], &p3 = m.points[v[3]];
    const auto g = p1_gradients(p0, p1, p2, p3);
    const auto s = tet_dual_faces(p0, p1, p2, p3);
    // S_ik oriented out of i: s[e] runs first -> second of local edge e.
    Vec3 out[4][4];
    for (int e = 0; e < 6; ++e) {
      const int i = kTetEdges[e][0], j = kTetEdges[e][1];
      out[i][j] = s[e];
      out[j][i] = -s[e];
    }
    std::array<std::array<double, 4>, 4> c{};
    for (int i = 0; i < 4; ++i) {
      Vec3 sum;  // sum over the dual faces of CV i in this tet
      for (int kk = 0; kk < 4; ++kk)
        if (kk != i) sum += out[i][kk];
      for (int j = 0; j < 4; ++j) c[i][j] = -dot(apply_k(g[j], k.kh[t], k.kv[t]), sum);
    }
    for (int e = 0; e < 6; ++e) {
      const int i = kTetEdges[e][0], j = kTetEdges[e][1];
      // Symmetric up to rounding (both equal the Galerkin entry): use the mean.
      a[d.tet_edges[t][e]] += 0.5 * (c[i][j] + c[j][i]);
    }
    if (tet_coeffs) (*tet_coeffs)[t] = c;
  }
  for (double& x : a) x = -x;  // T_ij = -A_ij
  return a;
}

WrongSignEdges count_wrong_sign_edges(const TetMesh& m, const DualMesh& d, const std::vector<double>& trans) {
  WrongSignEdges w;
  w.edges = d.edges.size();
  w.per_region.assign(m.region_names.size(), 0);
  std::vector<char> bad(d.edges.size(), 0);
  for (size_t e = 0; e < trans.size(); ++e) bad[e] = trans[e] < 0;
  for (char b : bad) w.total += b;
  std::vector<std::vector<char>> seen(m.region_names.size(), std::vector<char>());
  for (auto& s : seen) s.assign(d.edges.size(), 0);
  for (size_t t = 0; t < m.tets.size(); ++t)
    for (Index e : d.tet_edges[t])
      if (bad[e] && !seen[m.tet_region[t]][e]) {
        seen[m.tet_region[t]][e] = 1;
        ++w.per_region[m.tet_region[t]];
      }
  return w;
}

}  // namespace sbrm
