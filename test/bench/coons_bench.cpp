// Coons patch grid. Target (issue 2): a 1000 x 1000 grid in at most 0.1 s.
// Run: make bench   (or build/test/bench/sbrm_bench --benchmark_filter=Coons)

#include <benchmark/benchmark.h>

#include "core/coons_patch.hpp"

namespace {

// Patch s1 (the bottom) of the paper's model.
sbrm::CoonsPatch paper_s1() {
  using sbrm::NurbsCurve;
  const NurbsCurve c1(2, {{0, 0, 10}, {200, 0, 20}, {400, 0, 50}, {600, 0, 40}, {800, 0, 70}, {1000, 0, 0}},
                      {}, {0, 0, 0, 1.0 / 3, 0.5, 2.0 / 3, 1, 1, 1});
  const NurbsCurve c2(2, {{0, 500, 0}, {250, 500, 50}, {500, 500, 80}, {750, 500, 60}, {1000, 500, 0}}, {},
                      {0, 0, 0, 1.0 / 3, 2.0 / 3, 1, 1, 1});
  const NurbsCurve c3(2, {{0, 0, 10}, {0, 200, 0}, {0, 400, 50}, {0, 500, 0}}, {}, {0, 0, 0, 0.5, 1, 1, 1});
  const NurbsCurve c4(2, {{1000, 0, 0}, {1000, 150, 30}, {1000, 250, 30}, {1000, 400, 50}, {1000, 500, 0}},
                      {}, {0, 0, 0, 0.25, 0.75, 1, 1, 1});
  return sbrm::CoonsPatch({c1, c2, c3, c4}, 1e-6);
}

void BM_CoonsGrid(benchmark::State& state) {
  const sbrm::CoonsPatch s = paper_s1();
  const int n = static_cast<int>(state.range(0));
  for (auto _ : state) {
    sbrm::StructuredGrid g = s.grid(n, n);
    benchmark::DoNotOptimize(g.points.data());
  }
  state.SetItemsProcessed(state.iterations() * n * n);
}
BENCHMARK(BM_CoonsGrid)->Arg(20)->Arg(1000)->Unit(benchmark::kMillisecond);

void BM_CoonsPoint(benchmark::State& state) {
  const sbrm::CoonsPatch s = paper_s1();
  double u = 0.1234, v = 0.6789;
  for (auto _ : state) {
    benchmark::DoNotOptimize(s.point(u, v));
    u = u + 0.61803398875 - (u > 0.38196601125 ? 1.0 : 0.0);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CoonsPoint);

}  // namespace
