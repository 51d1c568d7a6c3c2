// libFuzzer target: the crossing of two curved patches (meshing/intersections_curved.hpp) on random
// pairs of bilinear patches in a 100 m box: a "horizon" with its four corners at heights 30..70 m
// and a "fault" with its four corners at x = 30..70 m, both twisted (not planar), so they always
// cross from the side y = 0 to the side y = 100 and the model resolves with `cross`. The bytes give
// the eight corner values (and whether a corner moves by 2^-40, a rounding-level near-degeneracy).
// resolve_intersections must return or refuse with a message, never crash. When it resolves,
// against oracles that do not use its code:
// - a brute-force exact one: the two patches sampled on 9 x 9 parameter grids of its own, every
//   pair of triangles intersected with exact constructions (Epeck), no broad phase: the segments must chain
//   into exactly one curve, whose two ends are where the patches' straight edges cross (exact, since the
//   grids' boundary edges are those straight curves): the derived curve's ends must be those points to 1e-9
//   m, and every point of the derived curve must lie within the soups' chord error (1 m here) of the oracle's
//   polyline;
// - the smooth surfaces: every sample of the derived curve on both patches (each bilinear patch is
//   its own closed form, z or x = a + b s + c t + d s t) within a hundredth of mesh.tolerance, the
//   fit's contract (meshing/intersections_curved.hpp);
// - the PLC of the resolved model passes the exact check and encloses the box's 10^6 m^3.
// Built by test/fuzz/run.sh (clang, libFuzzer); replayed on random inputs by the ctest
// fuzz_random.intersections.

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/model_parser.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/intersections.hpp"
#include "meshing/plc.hpp"
#include "meshing/plc_check.hpp"
#include "meshing/surface_assembly.hpp"

namespace {

using EK = CGAL::Exact_predicates_exact_constructions_kernel;

struct Bytes {
  const std::uint8_t* d;
  std::size_t n, at = 0;
  std::uint8_t next() { return at < n ? d[at++] : 0; }
};

[[noreturn]] void fail(const std::string& what, const std::string& model) {
  std::fprintf(stderr, "intersections oracle: %s\nthe model:\n%s\n", what.c_str(), model.c_str());
  std::abort();
}

std::string p3(double x, double y, double z) { return fmt::format("[{}, {}, {}]", x, y, z); }

// The model text: box sides, bottom, top split along the fault's bottom and top edges, the two
// bilinear patches. h[c]: horizon heights at corners (x, y) = (0,0), (100,0), (0,100), (100,100);
// f[c]: fault x at corners (y, z) = (0,0), (0,100), (100,0), (100,100).
std::string model_text(const std::array<double, 4>& h, const std::array<double, 4>& f) {
  std::string t =
      "name: fuzz\nbox: {x: [0, 100], y: [0, 100], z: [0, 100]}\nmesh: {target_edge_length: 50}\ncurves:\n";
  auto curve = [&](const std::string& name, const std::string& a, const std::string& b) {
    t += "  - {name: " + name + ", degree: 1, control_points: [" + a + ", " + b + "]}\n";
  };
  // The bottom (z = 0, b*) and the top (z = 100, t*), each split along the fault's edge there.
  for (const auto& [tag, z, south, north] :
       {std::tuple{"b", 0.0, f[0], f[2]}, std::tuple{"t", 100.0, f[1], f[3]}}) {
    const std::string k = tag;
    curve(k + "w_s", p3(0, 0, z), p3(south, 0, z));
    curve(k + "w_n", p3(0, 100, z), p3(north, 100, z));
    curve(k + "e_s", p3(south, 0, z), p3(100, 0, z));
    curve(k + "e_n", p3(north, 100, z), p3(100, 100, z));
    curve(k + "_w", p3(0, 0, z), p3(0, 100, z));
    curve(k + "_e", p3(100, 0, z), p3(100, 100, z));
    curve(k + "_mid", p3(south, 0, z), p3(north, 100, z));
  }
  curve("f_s", p3(f[0], 0, 0), p3(f[1], 0, 100));
  curve("f_n", p3(f[2], 100, 0), p3(f[3], 100, 100));
  curve("h_s", p3(0, 0, h[0]), p3(100, 0, h[1]));
  curve("h_n", p3(0, 100, h[2]), p3(100, 100, h[3]));
  curve("h_w", p3(0, 0, h[0]), p3(0, 100, h[2]));
  curve("h_e", p3(100, 0, h[1]), p3(100, 100, h[3]));
  t += R"(patches:
  - {name: bottom_west, curves: [bw_s, bw_n, b_w, b_mid]}
  - {name: bottom_east, curves: [be_s, be_n, b_mid, b_e]}
  - {name: horizon, curves: [h_s, h_n, h_w, h_e]}
  - {name: top_west, curves: [tw_s, tw_n, t_w, t_mid]}
  - {name: top_east, curves: [te_s, te_n, t_mid, t_e]}
  - {name: fault, curves: [f_s, f_n, b_mid, t_mid]}
intersections:
  - {cross: [horizon, fault]}
regions:
  - {name: lower_west, seed: [10, 50, 10]}
  - {name: lower_east, seed: [90, 50, 10]}
  - {name: upper_west, seed: [10, 50, 90]}
  - {name: upper_east, seed: [90, 50, 90]}
)";
  return t;
}

// The bilinear patch through four corners (s, t in [0, 1]).
struct Bilinear {
  std::array<std::array<double, 3>, 4> c;  // (0,0), (1,0), (0,1), (1,1)
  std::array<double, 3> at(double s, double t) const {
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k)
      p[k] = (1 - s) * (1 - t) * c[0][k] + s * (1 - t) * c[1][k] + (1 - s) * t * c[2][k] + s * t * c[3][k];
    return p;
  }
};

// Every triangle pair of the two 9 x 9 soups, exactly: the segments, chained.
std::vector<std::vector<EK::Point_3>> oracle(const Bilinear& a, const Bilinear& b) {
  constexpr int n = 9;
  auto soup = [&](const Bilinear& s) {
    std::vector<EK::Triangle_3> t;
    auto pt = [&](int i, int j) {
      const auto p = s.at(static_cast<double>(i) / (n - 1), static_cast<double>(j) / (n - 1));
      return EK::Point_3(p[0], p[1], p[2]);
    };
    for (int j = 0; j + 1 < n; ++j)
      for (int i = 0; i + 1 < n; ++i) {
        t.emplace_back(pt(i, j), pt(i + 1, j), pt(i + 1, j + 1));
        t.emplace_back(pt(i, j), pt(i + 1, j + 1), pt(i, j + 1));
      }
    return t;
  };
  const auto ta = soup(a), tb = soup(b);
  std::map<EK::Point_3, std::vector<EK::Point_3>, EK::Less_xyz_3> next;
  std::vector<std::pair<EK::Point_3, EK::Point_3>> segments;
  for (const auto& x : ta)
    for (const auto& y : tb) {
      if (!CGAL::do_intersect(x, y)) continue;
      const auto r = CGAL::intersection(x, y);
      if (!r) continue;
      if (const auto* s = boost::get<EK::Segment_3>(&*r)) {
        auto p = s->source(), q = s->target();
        if (EK::Less_xyz_3()(q, p)) std::swap(p, q);
        if (std::find(segments.begin(), segments.end(), std::pair{p, q}) != segments.end()) continue;
        segments.emplace_back(p, q);
        next[p].push_back(q);
        next[q].push_back(p);
      }
    }
  std::vector<std::vector<EK::Point_3>> chains;
  std::map<EK::Point_3, bool, EK::Less_xyz_3> used;
  for (const auto& [p, nb] : next) {
    if (nb.size() != 1 || used[p]) continue;
    std::vector<EK::Point_3> c{p};
    used[p] = true;
    EK::Point_3 prev = p, cur = nb[0];
    for (;;) {
      c.push_back(cur);
      used[cur] = true;
      const auto& v = next[cur];
      if (v.size() != 2) break;
      const EK::Point_3 nx = v[0] == prev ? v[1] : v[0];
      prev = cur;
      cur = nx;
    }
    chains.push_back(c);
  }
  return chains;
}

double point_polyline(const sbrm::Vec3& p, const std::vector<EK::Point_3>& poly) {
  double best = 1e300;
  for (size_t i = 1; i < poly.size(); ++i) {
    const sbrm::Vec3 a{CGAL::to_double(poly[i - 1].x()), CGAL::to_double(poly[i - 1].y()),
                       CGAL::to_double(poly[i - 1].z())};
    const sbrm::Vec3 b{CGAL::to_double(poly[i].x()), CGAL::to_double(poly[i].y()),
                       CGAL::to_double(poly[i].z())};
    const sbrm::Vec3 d = b - a;
    const double t = std::clamp(sbrm::dot(p - a, d) / sbrm::dot(d, d), 0.0, 1.0);
    best = std::min(best, sbrm::distance(p, a + t * d));
  }
  return best;
}

// How many inputs resolved (and were checked against the oracles) and how many were refused,
// printed at exit: a run whose inputs are all refused checks nothing.
std::size_t resolved = 0, refused = 0;
void report() {
  std::printf("intersections: %zu inputs resolved and checked, %zu refused\n", resolved, refused);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = std::atexit(report) == 0;
  (void)registered;
  if (size < 8) return 0;
  Bytes b{data, size};
  std::array<double, 4> h, f;
  for (auto* v : {&h, &f})
    for (double& x : *v) {
      const std::uint8_t byte = b.next();
      x = 30 + 40.0 * (byte & 0x7f) / 127 + ((byte & 0x80) ? 0x1p-40 : 0.0);
    }
  const std::string text = model_text(h, f);
  sbrm::Model m;
  try {
    m = sbrm::resolve_intersections(sbrm::parse_model(text, "fuzz.yaml"));
  } catch (const sbrm::InvalidInput& e) {
    for (const auto& d : e.diagnostics())
      if (d.message.empty()) fail("a refusal without a message", text);
    ++refused;
    return 0;  // a refusal with its reasons (a tangent point, a branch) is an answer
  }
  if (m.intersections.size() != 1)
    fail(fmt::format("{} derived curves, expected 1", m.intersections.size()), text);
  const Bilinear ha{{{{0, 0, h[0]}, {100, 0, h[1]}, {0, 100, h[2]}, {100, 100, h[3]}}}};
  const Bilinear fa{{{{f[0], 0, 0}, {f[1], 0, 100}, {f[2], 100, 0}, {f[3], 100, 100}}}};
  const auto chains = oracle(ha, fa);
  if (chains.size() != 1) fail(fmt::format("the oracle finds {} curves, the stage 1", chains.size()), text);
  const auto& x = m.intersections[0];
  const auto& c = chains[0];
  auto rounded = [](const EK::Point_3& p) {
    return sbrm::Vec3{CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
  };
  const sbrm::Vec3 o0 = rounded(c.front()), o1 = rounded(c.back());
  const double e0 = std::min(sbrm::distance(x.from, o0) + sbrm::distance(x.to, o1),
                             sbrm::distance(x.from, o1) + sbrm::distance(x.to, o0));
  if (e0 > 2e-9) fail(fmt::format("the ends differ from the oracle's by {} m", e0), text);
  const sbrm::CurveSampling s = sbrm::sample_curves(m);
  const auto& pts = s.curves[m.find_curve(x.curve)].points;
  for (const sbrm::Vec3& p : pts) {
    if (point_polyline(p, c) > 1.0) fail("a point of the derived curve is far from the oracle's", text);
    // On the horizon: z from (x, y) by the bilinear form; on the fault: x from (y, z).
    const double u = p.x / 100, v = p.y / 100;
    const double zh = ha.at(u, v)[2];
    const double tf = p.z / 100;  // the fault's s runs along z, its t along y
    const double xf = fa.at(tf, v)[0];
    const double within = 0.01 * m.mesh.tolerance;
    if (std::abs(p.z - zh) > within || std::abs(p.x - xf) > within)
      fail(fmt::format("a point of the derived curve is off the surfaces by {} / {} m", p.z - zh, p.x - xf),
           text);
  }
  const sbrm::SurfaceMesh sm = sbrm::build_surface_mesh(m, s);
  const sbrm::Plc plc = sbrm::build_plc(m, sm);
  const sbrm::PlcCheckResult r = sbrm::check_plc(plc, m.mesh.tolerance);
  if (!r.ok()) fail("the resolved model's PLC fails its check: " + r.problems.front().message, text);
  if (std::abs(plc.enclosed_volume - 1e6) > 1e-9 * 1e6) fail("the PLC does not enclose the box", text);
  ++resolved;
  return 0;
}
