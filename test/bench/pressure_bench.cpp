// Pressure solve and saturation step of the CVFEM solver (solver issue):
//   - one pressure solve on the paper model's default mesh and on a ~1M-tet mesh of it, with
//     SimplicialLDLT (symbolic analysis reused), with CG + incomplete Cholesky and with CG +
//     hypre BoomerAMG: setup and solve seconds, iterations, true relative residual;
//   - the explicit saturation step as edges processed per second, beside the memory-traffic bound
//     of that loop (bytes it must move per edge / measured copy bandwidth).
// Run: build/test/bench/sbrm_pressure_bench [--benchmark_filter=...]   (the 1M mesh takes ~10 s to build)

#include <benchmark/benchmark.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>

#include "core/model.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/surface_assembly.hpp"
#include "meshing/tetgen_backend.hpp"
#include "meshing/wells.hpp"
#include "solver/cvfem.hpp"
#ifdef SBRM_WITH_HYPRE
#include "solver/amg.hpp"
#endif
#include "solver/dual_mesh.hpp"

namespace {

using namespace sbrm;

struct Case {
  TetMesh mesh;
  DualMesh dual;
  std::vector<double> trans;
  std::vector<char> fixed;  // well nodes: Dirichlet
};

// The paper's model with its wells; max_volume 0 = the default mesh.
const Case& paper_case(double max_volume) {
  static std::map<double, std::unique_ptr<Case>> cache;
  auto& slot = cache[max_volume];
  if (slot) return *slot;
  slot = std::make_unique<Case>();
  Model m = read_model(std::string(SBRM_SOURCE_DIR) + "/data/paper/model.yaml");
  Plc plc = build_plc(m, build_surface_mesh(m, sample_curves(m)));
  const PlacedWells w = place_wells(m, plc);
  TetgenExtras x;
  x.points = w.extra_points;
  x.point_well = w.extra_point_well;
  x.point_size = well_sizing(plc, w, m.well_spacing(), m.mesh.well_growth, m.edge_length());
  TetgenOptions o;
  o.radius_edge = m.mesh.tetgen.radius_edge;
  o.min_dihedral = m.mesh.tetgen.min_dihedral;
  o.max_volume = max_volume;
  o.time_limit_s = 3600;
  slot->mesh = tetgen_mesh(plc, x, o).mesh;
  slot->dual = build_dual_mesh(slot->mesh);
  Permeability k;  // K = diag(1, 1, 0.1), as in the reference figures
  k.kh.assign(slot->mesh.tets.size(), 1.0);
  k.kv.assign(slot->mesh.tets.size(), 0.1);
  slot->trans = edge_transmissibility(slot->mesh, slot->dual, k);
  slot->fixed.assign(slot->mesh.points.size(), 0);
  for (const auto& nodes : w.nodes)
    for (const auto& n : nodes) slot->fixed[n.point] = 1;
  return *slot;
}

// The pressure matrix (unit mobility) and a right-hand side: injectors at 1, the producer at 0.
void system(const Case& c, Eigen::SparseMatrix<double>& A, Eigen::VectorXd& b) {
  const size_t np = c.mesh.points.size();
  std::vector<Index> u(np, kNone);
  Index n = 0;
  for (size_t i = 0; i < np; ++i)
    if (!c.fixed[i]) u[i] = n++;
  std::vector<double> pfix(np, 0.0);
  for (size_t i = 0; i < np; ++i)
    if (c.fixed[i]) pfix[i] = c.mesh.point_well[i] == 4 ? 0.0 : 1.0;  // well 4 is the producer
  std::vector<Eigen::Triplet<double>> t;
  b = Eigen::VectorXd::Zero(n);
  for (size_t e = 0; e < c.dual.edges.size(); ++e) {
    const Index i = c.dual.edges[e][0], j = c.dual.edges[e][1];
    const double w = c.trans[e];
    if (u[i] != kNone) t.emplace_back(u[i], u[i], w);
    if (u[j] != kNone) t.emplace_back(u[j], u[j], w);
    if (u[i] != kNone && u[j] != kNone) {
      t.emplace_back(u[i], u[j], -w);
      t.emplace_back(u[j], u[i], -w);
    } else if (u[i] != kNone) {
      b[u[i]] += w * pfix[j];
    } else if (u[j] != kNone) {
      b[u[j]] += w * pfix[i];
    }
  }
  A.resize(n, n);
  A.setFromTriplets(t.begin(), t.end());
}

double seconds(std::chrono::steady_clock::time_point a) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
}

// The system of the benchmark's mesh (its range(0): the maximum tet volume, 0 = default).
struct PressureSystem {
  const Case& c;
  Eigen::SparseMatrix<double> A;
  Eigen::VectorXd b;
};

PressureSystem pressure_system(const benchmark::State& state) {
  PressureSystem s{paper_case(static_cast<double>(state.range(0))), {}, {}};
  system(s.c, s.A, s.b);
  s.A.makeCompressed();
  return s;
}

// The counters every solver reports: size and the true relative residual of its solution.
void report_solution(benchmark::State& state, const PressureSystem& s, const Eigen::VectorXd& x) {
  state.counters["unknowns"] = static_cast<double>(s.A.rows());
  state.counters["tets"] = static_cast<double>(s.c.mesh.tets.size());
  state.counters["residual"] = (s.A * x - s.b).norm() / s.b.norm();
}

void BM_PressureLdlt(benchmark::State& state) {
  const PressureSystem sys = pressure_system(state);
  const auto& A = sys.A;
  const auto& b = sys.b;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    ldlt.analyzePattern(A);
    const double analyse = seconds(t0);
    t0 = std::chrono::steady_clock::now();
    ldlt.factorize(A);
    const double factor = seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const Eigen::VectorXd x = ldlt.solve(b);
    const double solve = seconds(t0);
    report_solution(state, sys, x);
    state.counters["analyse_s"] = analyse;
    state.counters["factor_s"] = factor;
    state.counters["solve_s"] = solve;
    state.counters["per_step_s"] = factor + solve;  // the symbolic analysis is reused across steps
  }
}
BENCHMARK(BM_PressureLdlt)->Arg(0)->Arg(580)->Iterations(1)->Unit(benchmark::kSecond);

void BM_PressureCgIc(benchmark::State& state) {
  const PressureSystem sys = pressure_system(state);
  const auto& A = sys.A;
  const auto& b = sys.b;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        cg;
    cg.setTolerance(1e-8);
    cg.compute(A);
    const double setup = seconds(t0);
    t0 = std::chrono::steady_clock::now();
    const Eigen::VectorXd x = cg.solve(b);
    const double solve = seconds(t0);
    report_solution(state, sys, x);
    state.counters["setup_s"] = setup;
    state.counters["solve_s"] = solve;
    state.counters["iterations"] = static_cast<double>(cg.iterations());
  }
}
BENCHMARK(BM_PressureCgIc)->Arg(0)->Arg(580)->Iterations(1)->Unit(benchmark::kSecond);

#ifdef SBRM_WITH_HYPRE
// hypre BoomerAMG (HMIS, ext+i interpolation, l1 Gauss-Seidel) as the preconditioner of CG, as
// sbrm's pressure solver uses it ("amg", and "auto" on large systems).
void BM_PressureAmg(benchmark::State& state) {
  const PressureSystem sys = pressure_system(state);
  const auto& A = sys.A;
  const auto& b = sys.b;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    AmgCg amg;
    amg.set_matrix(static_cast<int>(A.rows()), A.outerIndexPtr(), A.innerIndexPtr(), A.valuePtr());
    amg.refresh();
    const double setup = seconds(t0);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(A.rows());
    t0 = std::chrono::steady_clock::now();
    const size_t it = amg.solve(b.data(), x.data(), 1e-8);
    const double solve = seconds(t0);
    report_solution(state, sys, x);
    state.counters["setup_s"] = setup;
    state.counters["solve_s"] = solve;
    state.counters["total_s"] = setup + solve;
    state.counters["iterations"] = static_cast<double>(it);
    // One sparse matrix-vector product, the unit of work of every iterative solver: the solve in
    // these units says how much is the machine and how much the method.
    Eigen::VectorXd y(A.rows());
    t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < 20; ++k) y.noalias() = A * x;
    benchmark::DoNotOptimize(y.data());
    const double spmv = seconds(t0) / 20;
    state.counters["spmv_ms"] = 1e3 * spmv;
    state.counters["solve_in_spmv"] = solve / spmv;
    state.counters["total_in_spmv"] = (setup + solve) / spmv;
  }
}
BENCHMARK(BM_PressureAmg)->Arg(0)->Arg(580)->Iterations(1)->Unit(benchmark::kSecond);
#endif

// The saturation update's edge loop (as in solver/impes.cpp): per edge it reads two node ids
// (8 B), the flux (8 B), the upstream node's fractional flow (8 B, gathered) and adds into two
// node accumulators (2 x 16 B read+write, gathered): at least 56 B per edge.
void BM_SaturationEdgeLoop(benchmark::State& state) {
  const Case& c = paper_case(static_cast<double>(state.range(0)));
  const size_t ne = c.dual.edges.size(), np = c.mesh.points.size();
  std::vector<double> flux(ne), fw(np, 0.3), dS(np, 0.0);
  for (size_t e = 0; e < ne; ++e) flux[e] = (e % 3 == 0 ? -1.0 : 1.0) * 1e-6 * (1 + e % 7);
  for (auto _ : state) {
    std::fill(dS.begin(), dS.end(), 0.0);
    for (size_t e = 0; e < ne; ++e) {
      const Index i = c.dual.edges[e][0], j = c.dual.edges[e][1];
      const double w = flux[e] * fw[flux[e] >= 0 ? i : j];
      dS[i] -= w;
      dS[j] += w;
    }
    benchmark::DoNotOptimize(dS.data());
  }
  // Memory bandwidth of this machine: a large copy.
  static double bandwidth = [] {
    std::vector<char> a(512u << 20, 1), b(512u << 20);
    const auto t0 = std::chrono::steady_clock::now();
    std::memcpy(b.data(), a.data(), a.size());
    benchmark::DoNotOptimize(b.data());
    return 2.0 * a.size() / seconds(t0);  // bytes read + written per second
  }();
  state.SetItemsProcessed(state.iterations() * ne);
  state.counters["edges"] = static_cast<double>(ne);
  state.counters["bound_edges_per_s"] = bandwidth / 56.0;
  state.counters["bandwidth_GBps"] = bandwidth / 1e9;
}
BENCHMARK(BM_SaturationEdgeLoop)->Arg(0)->Arg(580)->Unit(benchmark::kMillisecond);

}  // namespace
