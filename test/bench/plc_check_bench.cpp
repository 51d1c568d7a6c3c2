// The exact PLC check alone, repeated: its phases' seconds (the fastest of the repetitions, so a
// busy machine shows less) on a model's PLC. Run: build/test/bench/sbrm_plc_check_bench MODEL [REPEATS]
// (test/bench/plc_check_vs_tetgen.sh makes the layered model of `make bench-plc`).

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <ctime>

#include "core/model.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/plc.hpp"
#include "meshing/plc_check.hpp"
#include "meshing/surface_assembly.hpp"

int main(int argc, char** argv) {
  using namespace sbrm;
  if (argc < 2) {
    fmt::print(stderr, "usage: {} MODEL [REPEATS]\n", argv[0]);
    return 2;
  }
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 5;
  const Model m = read_model(argv[1]);
  const Plc plc = build_plc(m, build_surface_mesh(m, sample_curves(m)));
  double best[5] = {1e300, 1e300, 1e300, 1e300, 1e300}, best_cpu = 1e300;
  auto cpu = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  PlcCheckResult r;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu();
    r = check_plc(plc, m.mesh.tolerance);
    best_cpu = std::min(best_cpu, cpu() - c0);
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double ph[5] = {total, r.points_s, r.broad_s, r.narrow_s, r.near_s};
    for (int k = 0; k < 5; ++k) best[k] = std::min(best[k], ph[k]);
  }
  fmt::print(
      "{} triangles, ok={}, {} candidate pairs, {} tested fully; fastest of {}: check {:.3f} s (points "
      "{:.3f}, "
      "boxes {:.3f}, pairs+tests {:.3f}, near contacts {:.3f}); CPU time {:.3f} s\n",
      plc.triangles.size(), r.ok(), r.pairs_tested, r.pairs_tested_fully, repeats, best[0], best[1], best[2],
      best[3], best[4], best_cpu);
  return 0;
}
