// One explicit transport step (solver/transport.hpp, SaturationTransport::advance) on structured tet
// meshes of a box too large for the caches (about 0.2M and 1.2M tets), for both schemes: edges per
// second beside the memory-traffic bound of the step, the bytes its loops must move at least
// (streamed arrays once, gathered node values once per use) over the machine's copy bandwidth.
// Run: build/test/bench/sbrm_transport_bench

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstring>
#include <map>
#include <memory>

#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/transport.hpp"
#include "test/solver/box_mesh.hpp"

namespace {

using namespace sbrm;

struct Case {
  TetMesh mesh;
  DualMesh dual;
  std::vector<double> flux, ext, inflow;
};

const Case& box_case(int n) {
  static std::map<int, std::unique_ptr<Case>> cache;
  auto& c = cache[n];
  if (c) return *c;
  c = std::make_unique<Case>();
  c->mesh = test::box_mesh(n, n, n / 2, 1.0);
  c->dual = build_dual_mesh(c->mesh);
  Permeability k;
  k.kh.assign(c->mesh.tets.size(), 1.0);
  k.kv.assign(c->mesh.tets.size(), 1.0);
  const std::vector<double> trans = edge_transmissibility(c->mesh, c->dual, k);
  const size_t np = c->mesh.points.size();
  c->flux.resize(c->dual.edges.size());
  std::vector<double> out(np, 0.0);
  for (size_t e = 0; e < c->dual.edges.size(); ++e) {
    const Vec3 d = c->mesh.points[c->dual.edges[e][1]] - c->mesh.points[c->dual.edges[e][0]];
    c->flux[e] = trans[e] * (d.x + 0.3 * d.y);  // p = -(x + 0.3 y)
    out[c->dual.edges[e][0]] += c->flux[e];
    out[c->dual.edges[e][1]] -= c->flux[e];
  }
  c->ext.assign(np, 0.0);
  for (const auto& b : c->dual.boundary) c->ext[b.node] = out[b.node];
  c->inflow.assign(np, 0.0);
  return *c;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double bandwidth() {
  static const double bw = [] {
    std::vector<char> a(512u << 20, 1), b(512u << 20);
    const auto t0 = std::chrono::steady_clock::now();
    std::memcpy(b.data(), a.data(), a.size());
    benchmark::DoNotOptimize(b.data());
    return 2.0 * a.size() / seconds(t0);
  }();
  return bw;
}

// Bytes a step must move at least, per edge, tet and node (double = 8 B, index = 4 B), counted
// from the loops of transport.cpp:
//  explicit step (once per stage): the flow edge (u, d, |F|: 16 B) and the gathered S_u, lo/hi_d
//    read and written (8 + 32); per node S, lo, hi, the leaving flow, ext, inflow, pore (56).
//  first-order stage: the flow edge (16), f_w[u] (8), ds_u and ds_d read and written (32); per node
//    S read, f_w written, the sources (inflow, ext), ds, pore, the result (56).
//  second-order additions (per stage): per tet the four node ids, the four gradients and the
//    volume (16 + 96 + 8), S at the corners (32) and four gradient accumulators read and written
//    (4 x 48); per edge the flow edge again with x_d - x_u (16 + 24), S and the first-order
//    result at both ends (32), lo/hi at both ends read and written (64), the gradient at u (24),
//    f_w[u] (8), the antidiffusive flux written and read back (16), P+/P- at both ends read and
//    written (64), then alpha's R's (32) and ds at both ends (32); per node about 15 doubles (120).
struct Traffic {
  double per_edge, per_tet, per_node;
};
Traffic traffic(TransportScheme scheme) {
  Traffic t{2 * (56 + 56), 0, 2 * (56 + 56)};  // two stages (Heun) for the second order, else one
  if (scheme == TransportScheme::FirstOrder) return {56 + 56, 0, 56 + 56};
  t.per_edge += 2 * (40 + 32 + 64 + 24 + 8 + 16 + 64 + 32 + 32);
  t.per_tet += 2 * (120 + 32 + 192);
  t.per_node += 2 * 120;
  return t;
}

void BM_TransportStep(benchmark::State& state) {
  const Case& c = box_case(static_cast<int>(state.range(0)));
  const auto scheme = state.range(1) ? TransportScheme::SecondOrder : TransportScheme::FirstOrder;
  TransportOptions o;
  o.scheme = scheme;
  o.stepping = TimeStepping::Explicit;
  Mobility mob;
  mob.relperm = {0.2, 2.0};
  const std::vector<double>& pore = c.dual.cv_volume;
  SaturationTransport tr(c.mesh, c.dual, pore, c.inflow, FractionalFlow::of(mob), o);
  tr.set_flow(c.flux, c.ext);
  std::vector<double> s(c.mesh.points.size());
  for (size_t i = 0; i < s.size(); ++i) s[i] = c.mesh.points[i].x < 10 ? 0.9 : 0.2;  // a front
  double restarts = 0;
  for (auto _ : state) {
    const TransportStep st = tr.advance(s, 1e30);
    restarts += static_cast<double>(st.restarts);
    benchmark::DoNotOptimize(st.dt);
  }
  state.counters["restarts_per_step"] = restarts / static_cast<double>(state.iterations());
  const double ne = static_cast<double>(c.dual.edges.size());
  const Traffic t = traffic(scheme);
  const double bytes = t.per_edge * ne + t.per_tet * static_cast<double>(c.mesh.tets.size()) +
                       t.per_node * static_cast<double>(c.mesh.points.size());
  state.SetItemsProcessed(state.iterations() * static_cast<long>(ne));
  state.counters["edges"] = ne;
  state.counters["tets"] = static_cast<double>(c.mesh.tets.size());
  state.counters["bytes_per_edge"] = bytes / ne;
  state.counters["bound_edges_per_s"] = bandwidth() / (bytes / ne);
  state.counters["bandwidth_GBps"] = bandwidth() / 1e9;
}
// 32 x 32 x 16 cubes: 0.1M tets; 60 x 60 x 30: 0.65M; 80 x 80 x 40: 1.5M tets.
BENCHMARK(BM_TransportStep)
    ->ArgsProduct({{32, 60, 80}, {0, 1}})
    ->ArgNames({"n", "second_order"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
