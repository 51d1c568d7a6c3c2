// libFuzzer target: the exact PLC check on arbitrary triangle soups. The bytes give a few points
// on a coarse grid (many coincident, collinear and coplanar configurations), some nudged by 2^-40
// (rounding-level near-degeneracies), triangles between them (a repeated corner included) on up
// to four surfaces, and the tolerance. The check must return (problems or none), never crash.
// Two oracles that do not depend on the check's own code:
// - a PLC it passes has no two triangles with the same three corners;
// - a brute-force exact one: every pair of non-degenerate triangles is intersected with exact
//   constructions (Epeck), and the pair is bad when the intersection is more than the corners
//   they share (nothing, the shared vertex, the shared edge). The check must report a pair problem
//   (intersection, t_junction, overlap, duplicate_facet) exactly when some pair is bad, and must
//   report one on the PLC of any bad pair alone. Every disagreement is a bug of one of the two.
// Built by test/fuzz/run.sh (clang, libFuzzer); replayed on test/fuzz/regressions/plc_check by the
// ctest fuzz_regression.plc_check.

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "meshing/plc.hpp"
#include "meshing/plc_check.hpp"

namespace {

struct Bytes {
  const std::uint8_t* d;
  std::size_t n, at = 0;
  std::uint8_t next() { return at < n ? d[at++] : 0; }
};

using EK = CGAL::Exact_predicates_exact_constructions_kernel;

EK::Point_3 ek(const sbrm::Vec3& p) { return {p.x, p.y, p.z}; }

bool degenerate(const sbrm::Plc& plc, const std::array<sbrm::Index, 3>& t) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
         CGAL::collinear(ek(plc.points[t[0]]), ek(plc.points[t[1]]), ek(plc.points[t[2]]));
}

// Do the two (non-degenerate) triangles meet in more than the corners they share? Exact.
bool bad_pair(const sbrm::Plc& plc, const std::array<sbrm::Index, 3>& a,
              const std::array<sbrm::Index, 3>& b) {
  std::vector<sbrm::Index> shared;
  for (sbrm::Index i : a)
    if (std::find(b.begin(), b.end(), i) != b.end()) shared.push_back(i);
  if (shared.size() == 3) return true;
  // Cheap exact rejection: disjoint bounding boxes.
  for (int k = 0; k < 3; ++k) {
    double alo = plc.points[a[0]][k], ahi = alo, blo = plc.points[b[0]][k], bhi = blo;
    for (int i = 1; i < 3; ++i) {
      alo = std::min(alo, plc.points[a[i]][k]);
      ahi = std::max(ahi, plc.points[a[i]][k]);
      blo = std::min(blo, plc.points[b[i]][k]);
      bhi = std::max(bhi, plc.points[b[i]][k]);
    }
    if (ahi < blo || bhi < alo) return false;
  }
  // Cheap exact rejection: the corners of one that are not shared all strictly on one side of the
  // other's plane (then the intersection is at most the shared corners).
  auto apart = [&](const std::array<sbrm::Index, 3>& t, const std::array<sbrm::Index, 3>& u) {
    int side = 0;
    for (sbrm::Index i : u) {
      if (std::find(shared.begin(), shared.end(), i) != shared.end()) continue;
      const int o = CGAL::orientation(ek(plc.points[t[0]]), ek(plc.points[t[1]]), ek(plc.points[t[2]]),
                                      ek(plc.points[i]));
      if (o == 0 || (side != 0 && o != side)) return false;
      side = o;
    }
    return true;
  };
  if (apart(a, b) || apart(b, a)) return false;
  const EK::Triangle_3 ta(ek(plc.points[a[0]]), ek(plc.points[a[1]]), ek(plc.points[a[2]]));
  const EK::Triangle_3 tb(ek(plc.points[b[0]]), ek(plc.points[b[1]]), ek(plc.points[b[2]]));
  const auto r = CGAL::intersection(ta, tb);
  if (!r) return false;  // disjoint: bad only if they shared corners, and they share at least one
  if (const EK::Point_3* p = boost::get<EK::Point_3>(&*r))
    return !(shared.size() == 1 && *p == ek(plc.points[shared[0]]));
  if (const EK::Segment_3* s = boost::get<EK::Segment_3>(&*r)) {
    if (shared.size() != 2) return true;
    const EK::Point_3 e0 = ek(plc.points[shared[0]]), e1 = ek(plc.points[shared[1]]);
    return !((s->source() == e0 && s->target() == e1) || (s->source() == e1 && s->target() == e0));
  }
  return true;  // a triangle or a polygon: an overlap
}

bool pair_problem(sbrm::PlcProblemKind k) {
  using K = sbrm::PlcProblemKind;
  return k == K::Intersection || k == K::TJunction || k == K::Overlap || k == K::DuplicateFacet;
}

bool reports_pair_problem(const sbrm::PlcCheckResult& r) {
  return std::any_of(r.problems.begin(), r.problems.end(),
                     [](const sbrm::PlcProblem& p) { return pair_problem(p.kind); });
}

[[noreturn]] void disagree(const char* what, const sbrm::Plc& plc, std::size_t i, std::size_t j) {
  std::fprintf(stderr, "the check and the exact oracle disagree: %s\n", what);
  for (std::size_t t : {i, j}) {
    if (t >= plc.triangles.size()) continue;
    std::fprintf(stderr, "  triangle %zu (surface %d):", t, plc.triangle_surface[t]);
    for (sbrm::Index v : plc.triangles[t])
      std::fprintf(stderr, " %d (%.17g, %.17g, %.17g)", v, plc.points[v].x, plc.points[v].y, plc.points[v].z);
    std::fprintf(stderr, "\n");
  }
  std::abort();
}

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

  // The exact oracle, every pair.
  const auto& T = plc.triangles;
  std::vector<std::pair<std::size_t, std::size_t>> bad;
  for (std::size_t i = 0; i < T.size(); ++i) {
    if (degenerate(plc, T[i])) continue;
    for (std::size_t j = i + 1; j < T.size(); ++j)
      if (!degenerate(plc, T[j]) && bad_pair(plc, T[i], T[j])) bad.emplace_back(i, j);
  }
  if (bad.empty() && reports_pair_problem(r))
    disagree("the check reports a pair problem, no pair is bad", plc, 0, 0);
  if (!bad.empty() && !reports_pair_problem(r))
    disagree("a pair is bad, the check reports no pair problem", plc, bad[0].first, bad[0].second);
  // The first few bad pairs, each alone.
  for (std::size_t k = 0; k < bad.size() && k < 4; ++k) {
    const auto [i, j] = bad[k];
    sbrm::Plc two;
    two.surfaces = plc.surfaces;
    two.points = plc.points;
    two.triangles = {T[i], T[j]};
    two.triangle_surface = {plc.triangle_surface[i], plc.triangle_surface[j]};
    if (!reports_pair_problem(sbrm::check_plc(two, tolerance)))
      disagree("a bad pair alone passes the check", plc, i, j);
  }
  return 0;
}
