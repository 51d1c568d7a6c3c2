#include "solver/dual_mesh.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "meshing/curve_sampling.hpp"
#include "meshing/surface_assembly.hpp"
#include "meshing/tetgen_backend.hpp"
#ifdef SBRM_WITH_CGAL_MESH3
#include "meshing/cgal_mesh3_backend.hpp"
#endif
#include "solver/cvfem.hpp"
#include "solver/impes.hpp"

namespace sbrm {
namespace {

// A TetGen or CGAL Mesh_3 mesh of an example model (a real mesh with slivers, not a hand-made
// one): the parameter is "tetgen:FILE" or "cgal:FILE". Meshed once per parameter.
const TetMesh& example_mesh(const std::string& param) {
  static std::map<std::string, TetMesh> cache;
  if (auto it = cache.find(param); it != cache.end()) return it->second;
  const std::string mesher = param.substr(0, param.find(':')), rel = param.substr(param.find(':') + 1);
  const Model m = read_model(std::string(SBRM_SOURCE_DIR) + "/" + rel);
  const Plc plc = build_plc(m, build_surface_mesh(m, sample_curves(m)));
#ifdef SBRM_WITH_CGAL_MESH3
  if (mesher == "cgal") return cache[param] = cgal_mesh(plc, m.mesh.cgal, m.edge_length()).mesh;
#endif
  return cache[param] = tetgen_mesh(plc, {}, {}).mesh;
}

class DualOnMeshes : public ::testing::TestWithParam<std::string> {};

TEST_P(DualOnMeshes, ControlVolumesSumToTheMeshVolume) {
  const TetMesh& m = example_mesh(GetParam());
  const DualMesh d = build_dual_mesh(m);
  double vm = 0, vc = 0;
  for (const auto& t : m.tets)
    vm += tet_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
  for (double v : d.cv_volume) vc += v;
  EXPECT_NEAR(vc, vm, 1e-12 * vm);
  EXPECT_EQ(d.node_tets.num_rows(), static_cast<Index>(m.points.size()));
  EXPECT_EQ(d.node_nodes.cols.size(), 2 * d.edges.size());
}

TEST_P(DualOnMeshes, DualFacesCloseEveryControlVolume) {
  // Interior node: its dual-face vector areas (oriented out of it) sum to zero; boundary node:
  // they cancel its outward boundary area vectors.
  const TetMesh& m = example_mesh(GetParam());
  const DualMesh d = build_dual_mesh(m);
  std::vector<Vec3> sum(m.points.size());
  std::vector<double> scale(m.points.size(), 0.0);
  for (size_t e = 0; e < d.edges.size(); ++e) {
    sum[d.edges[e][0]] += d.edge_area[e];
    sum[d.edges[e][1]] -= d.edge_area[e];
    for (Index v : d.edges[e]) scale[v] = std::max(scale[v], norm(d.edge_area[e]));
  }
  for (const auto& b : d.boundary) sum[b.node] += b.area;
  double worst = 0;
  for (size_t i = 0; i < sum.size(); ++i) worst = std::max(worst, norm(sum[i]) / scale[i]);
  EXPECT_LT(worst, 1e-12);
}

TEST_P(DualOnMeshes, CoefficientsEqualTheGalerkinStiffness) {
  const TetMesh& m = example_mesh(GetParam());
  const DualMesh d = build_dual_mesh(m);
  Permeability k;
  for (size_t t = 0; t < m.tets.size(); ++t) {  // anisotropic, different per region
    k.kh.push_back(1.0 + m.tet_region[t]);
    k.kv.push_back(0.1 * (1.0 + m.tet_region[t]));
  }
  std::vector<std::array<std::array<double, 4>, 4>> c;
  const auto trans = edge_transmissibility(m, d, k, &c);
  double worst = 0;
  std::vector<double> galerkin_edge(d.edges.size(), 0.0);
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const auto& v = m.tets[t];
    const auto g =
        galerkin_stiffness(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]], k.kh[t], k.kv[t]);
    double sc = 0;
    for (int i = 0; i < 4; ++i) sc = std::max(sc, std::abs(g[i][i]));
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) worst = std::max(worst, std::abs(c[t][i][j] - g[i][j]) / sc);
    for (int e = 0; e < 6; ++e) galerkin_edge[d.tet_edges[t][e]] += g[kTetEdges[e][0]][kTetEdges[e][1]];
  }
  EXPECT_LT(worst, 1e-12);
  for (size_t e = 0; e < d.edges.size(); ++e)
    EXPECT_NEAR(trans[e], -galerkin_edge[e], 1e-12 * (1 + std::abs(galerkin_edge[e])));
}

TEST_P(DualOnMeshes, LinearPressureIsReproducedWithTheExactFlux) {
  // Patch test: p = a.x + b fixed on the boundary nodes; the interior nodes must take the linear
  // values and each boundary control volume must carry the exact flux (K grad p) . A_boundary.
  const TetMesh& m = example_mesh(GetParam());
  const DualMesh d = build_dual_mesh(m);
  Permeability k;
  k.kh.assign(m.tets.size(), 2.0);
  k.kv.assign(m.tets.size(), 0.5);
  const auto trans = edge_transmissibility(m, d, k);
  const Vec3 a{0.3, -0.7, 1.1};
  auto exact = [&](const Vec3& x) { return dot(a, x) + 5.0; };
  FlowProblem pb;
  pb.k = k;
  pb.porosity.assign(m.tets.size(), 0.2);
  pb.dirichlet.assign(m.points.size(), std::numeric_limits<double>::quiet_NaN());
  pb.inflow.assign(m.points.size(), 0.0);
  std::vector<char> on_boundary(m.points.size(), 0);
  for (const auto& b : d.boundary) on_boundary[b.node] = 1;
  for (size_t i = 0; i < m.points.size(); ++i)
    if (on_boundary[i]) pb.dirichlet[i] = exact(m.points[i]);
  // Solve with unit mobility through the solver's own pressure path: one fixed-pressure step.
  pb.relperm = {0.0, 2.0};
  pb.mu_w = pb.mu_o = 1.0;  // krw + kro = 1 at Sw = 0 and 1: choose Sw = 1 (water only)
  pb.initial_sw = 1.0;
  pb.end_time = 1e-9;
  pb.fixed_pressure = true;
  pb.outputs = 1;
  std::vector<LinearSolver> solvers{LinearSolver::Ldlt, LinearSolver::Cg, LinearSolver::Auto};
  if (amg_built()) solvers.push_back(LinearSolver::Amg);
  for (const LinearSolver solver : solvers) {
    pb.linear_solver = solver;
    const FlowResult r = run_impes(m, d, pb);
    double worst = 0, scale = 0;
    for (size_t i = 0; i < m.points.size(); ++i) {
      worst = std::max(worst, std::abs(r.pressure[i] - exact(m.points[i])));
      scale = std::max(scale, std::abs(exact(m.points[i])));
    }
    EXPECT_LT(worst / scale, 1e-9) << to_string(solver);
    // Flux: out_i = sum_j T_ij (p_i - p_j) equals (K grad p) . A_boundary,i.
    const Vec3 kg{2.0 * a.x, 2.0 * a.y, 0.5 * a.z};
    std::vector<double> out(m.points.size(), 0.0), expect(m.points.size(), 0.0);
    for (size_t e = 0; e < d.edges.size(); ++e) {
      const Index i = d.edges[e][0], j = d.edges[e][1];
      const double f = trans[e] * (exact(m.points[i]) - exact(m.points[j]));
      out[i] += f;
      out[j] -= f;
    }
    for (const auto& b : d.boundary) expect[b.node] += dot(kg, b.area);
    double fworst = 0, fscale = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      fworst = std::max(fworst, std::abs(out[i] - expect[i]));
      fscale = std::max(fscale, std::abs(expect[i]));
    }
    EXPECT_LT(fworst / fscale, 1e-12) << to_string(solver);
  }
}

std::vector<std::string> meshes() {
  std::vector<std::string> v;
  for (const char* mesher : {"tetgen",
#ifdef SBRM_WITH_CGAL_MESH3
                             "cgal"
#endif
       })
    for (const char* model : {"data/examples/layered_box.yaml", "data/examples/crossing_pair.yaml"})
      v.push_back(std::string(mesher) + ":" + model);
  return v;
}

INSTANTIATE_TEST_SUITE_P(Dual, DualOnMeshes, ::testing::ValuesIn(meshes()), [](const auto& p) {
  std::string n = p.param;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
});

}  // namespace
}  // namespace sbrm
