// NURBS point evaluation. Target (issue 2): at most 40 ns a point for a quadratic curve.
// Run: make bench   (or build/test/bench/sbrm_bench --benchmark_filter=Nurbs)

#include <benchmark/benchmark.h>

#include <random>

#include "core/nurbs_curve.hpp"

namespace {

sbrm::NurbsCurve paper_c1() {
  return sbrm::NurbsCurve(2,
                          {{0, 0, 10}, {200, 0, 20}, {400, 0, 50}, {600, 0, 40}, {800, 0, 70}, {1000, 0, 0}},
                          {}, {0, 0, 0, 1.0 / 3, 0.5, 2.0 / 3, 1, 1, 1});
}

std::vector<double> random_params(size_t n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> uni(0, 1);
  std::vector<double> u(n);
  for (auto& x : u) x = uni(rng);
  return u;
}

void BM_NurbsQuadraticPoint(benchmark::State& state) {
  const sbrm::NurbsCurve c = paper_c1();
  const auto u = random_params(4096);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(c.point(u[i++ & 4095]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NurbsQuadraticPoint);

void BM_NurbsQuadraticRationalPoint(benchmark::State& state) {
  const sbrm::NurbsCurve c(2, {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {1, 0.7071067811865476, 1});
  const auto u = random_params(4096);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(c.point(u[i++ & 4095]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NurbsQuadraticRationalPoint);

void BM_NurbsQuadraticDerivatives(benchmark::State& state) {
  const sbrm::NurbsCurve c = paper_c1();
  const auto u = random_params(4096);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(c.derivatives(u[i++ & 4095]));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NurbsQuadraticDerivatives);

}  // namespace
