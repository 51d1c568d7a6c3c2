// libFuzzer target: the exact PLC check on arbitrary triangle soups. The bytes give a few points
// on a coarse grid (many coincident, collinear and coplanar configurations), some nudged by 2^-40
// (rounding-level near-degeneracies), triangles between them (a repeated corner included) on up
// to four surfaces, and the tolerance. The check must return (problems or none), never crash;
// and a PLC it passes must have no two triangles with the same three corners (one property that
// does not depend on the check's own code).
// Built by test/fuzz/run.sh (clang, libFuzzer); replayed on test/fuzz/regressions/plc_check by the
// ctest fuzz_regression.plc_check.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "meshing/plc.hpp"
#include "meshing/plc_check.hpp"

namespace {

struct Bytes {
  const std::uint8_t* d;
  std::size_t n, at = 0;
  std::uint8_t next() { return at < n ? d[at++] : 0; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 8) return 0;
  Bytes b{data, size};
  sbrm::Plc plc;
  const int num_surfaces = 1 + b.next() % 4;
  for (int s = 0; s < num_surfaces; ++s)
    plc.surfaces.push_back(
        {"s" + std::to_string(s), s % 2 ? sbrm::SurfaceKind::Side : sbrm::SurfaceKind::Patch, s});
  const double tolerance = std::array<double, 4>{0.0, 1e-3, 0.1, 0.5}[b.next() % 4];
  const int num_points = 3 + b.next() % 29;
  for (int i = 0; i < num_points; ++i) {
    double c[3];
    for (double& v : c) {
      const std::uint8_t x = b.next();
      v = static_cast<double>(x & 0x0f) + ((x & 0x10) ? 0.5 : 0.0) + ((x & 0x80) ? 0x1p-40 : 0.0);
    }
    plc.points.push_back({c[0], c[1], c[2]});
  }
  while (b.at + 4 <= b.n && plc.triangles.size() < 64) {
    std::array<sbrm::Index, 3> t;
    for (auto& v : t) v = b.next() % num_points;
    plc.triangles.push_back(t);
    plc.triangle_surface.push_back(b.next() % num_surfaces);
  }
  const sbrm::PlcCheckResult r = sbrm::check_plc(plc, tolerance);
  if (r.ok()) {
    std::set<std::array<sbrm::Index, 3>> seen;
    for (auto t : plc.triangles) {
      std::sort(t.begin(), t.end());
      if (!seen.insert(t).second) {
        std::fprintf(stderr, "the check passed two triangles with the corners %d %d %d\n", t[0], t[1], t[2]);
        std::abort();
      }
    }
  }
  for (const auto& p : r.problems)
    if (p.message.empty()) {
      std::fprintf(stderr, "a %s problem without a message\n", sbrm::to_string(p.kind).c_str());
      std::abort();
    }
  return 0;
}
