// Exact PLC self-intersection check. CGAL stays inside this file.

#include "meshing/plc_check.hpp"

#include <CGAL/Cartesian_converter.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <thread>
#include <unordered_map>

#include "meshing/box_pairs.hpp"
#include "meshing/plc_geometry.hpp"

namespace sbrm {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = K::Point_3;
// Exact rational constructions (no lazy, shared state: safe in the worker threads), for the one
// construction of the check: where two crossing triangles meet, for the message.
using QK = CGAL::Simple_cartesian<CGAL::Exact_rational>;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, Index>;

P3 cg(const Vec3& p) { return {p.x, p.y, p.z}; }
std::string fmt_point(const Vec3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x, p.y, p.z); }

using K2 = K::Point_2;

// The axis k when every point has exactly the same coordinate k (they lie in the plane x_k = c:
// box sides, flat surfaces), else -1. Exact: no arithmetic.
template <size_t N>
int common_axis(const std::array<const Vec3*, N>& p) {
  for (int k = 0; k < 3; ++k) {
    bool same = true;
    for (size_t i = 1; i < N && same; ++i) same = (*p[i])[k] == (*p[0])[k];
    if (same) return k;
  }
  return -1;
}

K2 drop(const Vec3& p, int k) { return k == 0 ? K2(p.y, p.z) : k == 1 ? K2(p.x, p.z) : K2(p.x, p.y); }

// Exact collinearity; in a coordinate plane by the 2D orientation there (CGAL's 3D test meets
// exact zeros there, which its filters leave to exact arithmetic).
bool collinear(const Vec3& a, const Vec3& b, const Vec3& c) {
  const int k = common_axis(std::array<const Vec3*, 3>{&a, &b, &c});
  if (k >= 0) return CGAL::orientation(drop(a, k), drop(b, k), drop(c, k)) == CGAL::COLLINEAR;
  return CGAL::collinear(cg(a), cg(b), cg(c));
}

bool boxes_apart(const std::array<const Vec3*, 2>& seg, const std::array<const Vec3*, 3>& tri) {
  for (int k = 0; k < 3; ++k) {
    const double slo = std::min((*seg[0])[k], (*seg[1])[k]), shi = std::max((*seg[0])[k], (*seg[1])[k]);
    const double tlo = std::min({(*tri[0])[k], (*tri[1])[k], (*tri[2])[k]});
    const double thi = std::max({(*tri[0])[k], (*tri[1])[k], (*tri[2])[k]});
    if (shi < tlo || thi < slo) return true;
  }
  return false;
}

// The points strictly on one side of the plane through (a, b, c): filtered orientation, exact.
bool one_side(const Vec3& a, const Vec3& b, const Vec3& c, std::initializer_list<const Vec3*> pts) {
  int side = 0;
  for (const Vec3* q : pts) {
    const int o = CGAL::orientation(cg(a), cg(b), cg(c), cg(*q));
    if (o == 0 || (side != 0 && o != side)) return false;
    side = o;
  }
  return true;
}

// True only when the two non-degenerate triangles, which share the vertices they share by index,
// certainly meet in nothing but those: exact tests that are cheap where the full ones are not
// (coplanar facets in a coordinate plane, where every 3D orientation is exactly zero and CGAL's
// filters fall back to exact arithmetic). False means "test fully", not "bad".
bool no_problem_quickly(const std::vector<Vec3>& P, const std::array<Index, 3>& a,
                        const std::array<Index, 3>& b) {
  int ia[3] = {-1, -1, -1}, shared = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (a[i] == b[j]) {
        ia[i] = j;
        ++shared;
      }
  const Vec3 *A[3] = {&P[a[0]], &P[a[1]], &P[a[2]]}, *B[3] = {&P[b[0]], &P[b[1]], &P[b[2]]};
  if (shared == 3) return false;
  if (shared == 2) {
    // Overlap needs coplanar facets; across the shared edge, in a coordinate plane, the two third
    // vertices on opposite sides of the edge's line is no overlap.
    int ka = 0, kb = 0;
    for (int i = 0; i < 3; ++i)
      if (ia[i] < 0) ka = i;
    bool in_b[3] = {false, false, false};
    for (int i = 0; i < 3; ++i)
      if (ia[i] >= 0) in_b[ia[i]] = true;
    for (int j = 0; j < 3; ++j)
      if (!in_b[j]) kb = j;
    const Vec3 &e0 = *A[(ka + 1) % 3], &e1 = *A[(ka + 2) % 3];
    const int k = common_axis(std::array<const Vec3*, 4>{&e0, &e1, A[ka], B[kb]});
    if (k < 0) return CGAL::orientation(cg(e0), cg(e1), cg(*A[ka]), cg(*B[kb])) != CGAL::COPLANAR;
    const auto oa = CGAL::orientation(drop(e0, k), drop(e1, k), drop(*A[ka], k));
    const auto ob = CGAL::orientation(drop(e0, k), drop(e1, k), drop(*B[kb], k));
    return oa != CGAL::COLLINEAR && ob != CGAL::COLLINEAR && oa != ob;
  }
  if (shared == 1) {
    int va = 0, vb = 0;
    for (int i = 0; i < 3; ++i)
      if (ia[i] >= 0) va = i, vb = ia[i];
    const Vec3 &v = *A[va], &a1 = *A[(va + 1) % 3], &a2 = *A[(va + 2) % 3];
    const Vec3 &b1 = *B[(vb + 1) % 3], &b2 = *B[(vb + 2) % 3];
    // They meet beyond v exactly when the far edge of one meets the other (see test_pair).
    const bool a_clear = boxes_apart({&a1, &a2}, {B[0], B[1], B[2]});
    const bool b_clear = boxes_apart({&b1, &b2}, {A[0], A[1], A[2]});
    if (a_clear && b_clear) return true;
    const int k = common_axis(std::array<const Vec3*, 5>{&v, &a1, &a2, &b1, &b2});
    if (k >= 0) {
      const K::Triangle_2 ta(drop(v, k), drop(a1, k), drop(a2, k)), tb(drop(v, k), drop(b1, k), drop(b2, k));
      return (a_clear || !CGAL::do_intersect(K::Segment_2(drop(a1, k), drop(a2, k)), tb)) &&
             (b_clear || !CGAL::do_intersect(K::Segment_2(drop(b1, k), drop(b2, k)), ta));
    }
    return one_side(v, a1, a2, {&b1, &b2}) || one_side(v, b1, b2, {&a1, &a2});
  }
  const int k = common_axis(std::array<const Vec3*, 6>{A[0], A[1], A[2], B[0], B[1], B[2]});
  if (k >= 0)
    return !CGAL::do_intersect(K::Triangle_2(drop(*A[0], k), drop(*A[1], k), drop(*A[2], k)),
                               K::Triangle_2(drop(*B[0], k), drop(*B[1], k), drop(*B[2], k)));
  return one_side(*A[0], *A[1], *A[2], {B[0], B[1], B[2]}) ||
         one_side(*B[0], *B[1], *B[2], {A[0], A[1], A[2]});
}

}  // namespace

// box_intersection_d's cutoff (below it, pairs are tested by scanning): 1000 is 2.1x faster than
// the default 10 on a 192,626-triangle layered PLC (test/bench/plc_check_vs_tetgen.sh).
constexpr std::ptrdiff_t kBoxCutoff = 1000;

PlcCheckResult check_plc(const Plc& plc, double tol, size_t max_reported) {
  PlcCheckResult res;
  res.problems = plc.problems;
  const auto& P = plc.points;
  const auto& T = plc.triangles;
  // At most 3 problems per class and pair of surfaces (and max_reported in all) are listed;
  // the rest are counted and summarised per class and pair at the end, so that every class and
  // pair found shows in the list.
  std::map<std::string, size_t> per_key, listed_of_key;
  std::map<std::string, PlcProblem> first_of_key;
  size_t listed = 0;
  auto report = [&](PlcProblem p) {
    ++res.num_problems_found;
    std::string key = to_string(p.kind);
    for (int s : p.surfaces) key += "|" + std::to_string(s);
    first_of_key.emplace(key, p);
    const bool repeat = std::any_of(res.problems.begin(), res.problems.end(),
                                    [&](const PlcProblem& q) { return q.message == p.message; });
    if (repeat) return;  // the same message from another pair of facets at the same point
    if (per_key[key]++ < 3 && listed < max_reported) {
      ++listed;
      ++listed_of_key[key];
      res.problems.push_back(std::move(p));
    }
  };
  auto sname = [&](int s) { return plc.surfaces[s].name; };

  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  auto lap = [&](double& into) {
    const auto t1 = Clock::now();
    into = std::chrono::duration<double>(t1 - t0).count();
    t0 = t1;
  };
  // Duplicate points: distinct points closer than the tolerance. Hash grid with cells of 4 x the
  // tolerance: a point's tolerance ball nearly always lies in one cell, so one lookup suffices.
  // With no tolerance (the TetGen backend's call) there is nothing to find: a cell size of 0 made
  // v / cs infinite or NaN and its conversion to an integer undefined (UBSan, issue #7).
  if (tol > 0) {
    struct Cell {
      long long i, j, k;
      bool operator==(const Cell& o) const { return i == o.i && j == o.j && k == o.k; }
    };
    struct H {
      size_t operator()(const Cell& c) const {  // unsigned: wraps instead of overflowing
        return std::hash<unsigned long long>()(static_cast<unsigned long long>(c.i) * 73856093ULL ^
                                               static_cast<unsigned long long>(c.j) * 19349663ULL ^
                                               static_cast<unsigned long long>(c.k) * 83492791ULL);
      }
    };
    const double cs = 4 * tol;
    std::unordered_multimap<Cell, Index, H> grid;
    grid.reserve(P.size());
    // Cell indices clamped far inside the range of long long (a tiny tolerance, huge coordinates).
    auto idx = [&](double v) { return static_cast<long long>(std::clamp(std::floor(v / cs), -1e15, 1e15)); };
    for (size_t i = 0; i < P.size(); ++i) {
      const Vec3& p = P[i];
      for (long long ci = idx(p.x - tol); ci <= idx(p.x + tol); ++ci)
        for (long long cj = idx(p.y - tol); cj <= idx(p.y + tol); ++cj)
          for (long long ck = idx(p.z - tol); ck <= idx(p.z + tol); ++ck) {
            auto range = grid.equal_range({ci, cj, ck});
            for (auto it = range.first; it != range.second; ++it)
              if (distance(P[it->second], p) <= tol)
                report(
                    {PlcProblemKind::DuplicatePoints,
                     fmt::format(
                         "points {} and {} are {:.3g} m apart, closer than the tolerance {:g} m but not the "
                         "same point (curves that should meet do not share their end points?)",
                         fmt_point(P[it->second]), fmt_point(p), distance(P[it->second], p), tol),
                     p,
                     {}});
          }
      grid.emplace(Cell{idx(p.x), idx(p.y), idx(p.z)}, static_cast<Index>(i));
    }
  }
  lap(res.points_s);
  // Degenerate facets.
  std::vector<bool> degenerate(T.size(), false);
  for (size_t t = 0; t < T.size(); ++t) {
    const auto& v = T[t];
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2] || collinear(P[v[0]], P[v[1]], P[v[2]])) {
      degenerate[t] = true;
      report({PlcProblemKind::DegenerateFacet,
              fmt::format("a facet of surface '{}' at {} has collinear corners (zero area)",
                          sname(plc.triangle_surface[t]), fmt_point(P[v[0]])),
              P[v[0]],
              {plc.triangle_surface[t]}});
    }
  }

  // Broad phase: the pairs of triangles whose boxes meet (closed boxes), from a uniform grid on
  // every core (meshing/box_pairs.hpp), or CGAL's box_intersection_d where a grid does not suit the
  // boxes. Each pair once, as (lower index, higher index): the narrow phase's result does not
  // depend on which found it.
  // The near contacts' pairs come from the same pass: the boxes are grown by half their search
  // distance (far below a facet's size), and a pair whose tight boxes meet is also tested exactly.
  const NearContactSearch near(plc, tol);
  const double grow = near.grow();
  std::vector<Index> live;  // the non-degenerate triangles
  std::vector<Box3> tight, grown;
  live.reserve(T.size());
  tight.reserve(T.size());
  for (size_t t = 0; t < T.size(); ++t) {
    if (degenerate[t]) continue;
    const auto& v = T[t];
    live.push_back(static_cast<Index>(t));
    tight.push_back(triangle_box(P[v[0]], P[v[1]], P[v[2]]));
  }
  if (grow > 0) {
    grown.reserve(tight.size());
    for (size_t i = 0; i < live.size(); ++i) {
      const auto& v = T[live[i]];
      grown.push_back(triangle_box(P[v[0]], P[v[1]], P[v[2]], grow));
    }
  }
  lap(res.broad_s);

  // Narrow phase, exact; the candidate pairs are split between threads, and the problems found
  // are reported in candidate order, so the result does not depend on the thread count.
  auto test_pair = [&](Index ta, Index tb) -> std::optional<PlcProblem> {
    const auto& a = T[ta];
    const auto& b = T[tb];
    int shared = 0;
    int ia[3] = {-1, -1, -1};  // for each vertex of a: index in b, or -1
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (a[i] == b[j]) {
          ia[i] = j;
          ++shared;
        }
    const P3 A[3] = {cg(P[a[0]]), cg(P[a[1]]), cg(P[a[2]])};
    const P3 B[3] = {cg(P[b[0]]), cg(P[b[1]]), cg(P[b[2]])};
    bool bad = false;
    Vec3 where;
    PlcProblemKind kind = PlcProblemKind::Intersection;
    if (shared == 3) {
      bad = true;
      where = P[a[0]];
      kind = PlcProblemKind::DuplicateFacet;
    } else if (shared == 2) {
      // Shared edge: they overlap only if coplanar with both third vertices on one side of it.
      int ka = 0, kb = 0;
      for (int i = 0; i < 3; ++i)
        if (ia[i] < 0) ka = i;
      bool in_b[3] = {false, false, false};
      for (int i = 0; i < 3; ++i)
        if (ia[i] >= 0) in_b[ia[i]] = true;
      for (int j = 0; j < 3; ++j)
        if (!in_b[j]) kb = j;
      const P3& e0 = A[(ka + 1) % 3];
      const P3& e1 = A[(ka + 2) % 3];
      if (CGAL::orientation(e0, e1, A[ka], B[kb]) == CGAL::COPLANAR &&
          CGAL::coplanar_orientation(e0, e1, A[ka], B[kb]) == CGAL::POSITIVE) {
        bad = true;
        where = P[b[kb]];
        kind = PlcProblemKind::Overlap;
      }
    } else if (shared == 1) {
      int va = 0, vb = 0;
      for (int i = 0; i < 3; ++i)
        if (ia[i] >= 0) {
          va = i;
          vb = ia[i];
        }
      // Sharing the vertex v, they meet elsewhere exactly when the edge of one opposite v meets the
      // other: walking from v into both, one of them ends first, on its far edge, inside the other
      // (or along one of their edges, which ends at a far corner). Then a far corner on the other
      // is a T-junction, coplanar facets overlap, and otherwise they cross.
      const P3& v = A[va];
      const P3 &a1 = A[(va + 1) % 3], &a2 = A[(va + 2) % 3];
      const P3 &b1 = B[(vb + 1) % 3], &b2 = B[(vb + 2) % 3];
      const K::Triangle_3 ta3(A[0], A[1], A[2]), tb3(B[0], B[1], B[2]);
      const bool a_far = CGAL::do_intersect(K::Segment_3(a1, a2), tb3);
      if (a_far || CGAL::do_intersect(K::Segment_3(b1, b2), ta3)) {
        bad = true;
        where = a_far ? 0.5 * (P[a[(va + 1) % 3]] + P[a[(va + 2) % 3]])
                      : 0.5 * (P[b[(vb + 1) % 3]] + P[b[(vb + 2) % 3]]);
        for (int k = 1; k < 3 && kind == PlcProblemKind::Intersection; ++k) {
          if (tb3.has_on(A[(va + k) % 3])) {
            kind = PlcProblemKind::TJunction;
            where = P[a[(va + k) % 3]];
          } else if (ta3.has_on(B[(vb + k) % 3])) {
            kind = PlcProblemKind::TJunction;
            where = P[b[(vb + k) % 3]];
          }
        }
        if (kind == PlcProblemKind::Intersection && CGAL::orientation(v, a1, a2, b1) == CGAL::COPLANAR &&
            CGAL::orientation(v, a1, a2, b2) == CGAL::COPLANAR) {
          kind = PlcProblemKind::Overlap;
          where = P[a[va]];
        }
      }
    } else {
      if (CGAL::do_intersect(K::Triangle_3(A[0], A[1], A[2]), K::Triangle_3(B[0], B[1], B[2]))) {
        bad = true;
        // A vertex of one lying on the other is a T-junction; otherwise a crossing.
        where = P[a[0]];
        for (int i = 0; i < 3 && kind == PlcProblemKind::Intersection; ++i) {
          if (K::Triangle_3(B[0], B[1], B[2]).has_on(A[i])) {
            kind = PlcProblemKind::TJunction;
            where = P[a[i]];
          } else if (K::Triangle_3(A[0], A[1], A[2]).has_on(B[i])) {
            kind = PlcProblemKind::TJunction;
            where = P[b[i]];
          }
        }
        if (kind == PlcProblemKind::Intersection) {
          // Constructed exactly: Epick's inexact intersection of two nearly degenerate triangles can
          // produce NaN, which CGAL then hands to an exact predicate, and GMP aborts (SIGFPE; found
          // by the PLC-check fuzzer, test/fuzz/regressions/plc_check/issue_7_nan_intersection).
          const CGAL::Cartesian_converter<K, QK> exact;
          const auto r = CGAL::intersection(exact(K::Triangle_3(A[0], A[1], A[2])),
                                            exact(K::Triangle_3(B[0], B[1], B[2])));
          auto to_vec = [](const QK::Point_3& q) {
            return Vec3{CGAL::to_double(q.x()), CGAL::to_double(q.y()), CGAL::to_double(q.z())};
          };
          if (r) {
            if (const QK::Point_3* p = boost::get<QK::Point_3>(&*r))
              where = to_vec(*p);
            else if (const QK::Segment_3* s = boost::get<QK::Segment_3>(&*r))
              where = to_vec(s->source());
            else if (const QK::Triangle_3* t = boost::get<QK::Triangle_3>(&*r))  // coplanar
              where = to_vec(t->vertex(0));
            else if (const auto* poly = boost::get<std::vector<QK::Point_3>>(&*r); poly && !poly->empty())
              where = to_vec(poly->front());
          }
        }
      }
    }
    if (!bad) return std::nullopt;
    // The surfaces in the order of their ids: the broad phase gives a pair in either order.
    const int sa = std::min(plc.triangle_surface[ta], plc.triangle_surface[tb]);
    const int sb = std::max(plc.triangle_surface[ta], plc.triangle_surface[tb]);
    const char* what = kind == PlcProblemKind::TJunction
                           ? "meet in a T-junction (a vertex of one lies on the other but is not its vertex)"
                       : kind == PlcProblemKind::Overlap        ? "overlap"
                       : kind == PlcProblemKind::DuplicateFacet ? "repeat a facet"
                                                                : "intersect";
    const std::string surf = sa == sb ? fmt::format("two facets of surface '{}'", sname(sa))
                                      : fmt::format("surfaces '{}' and '{}'", sname(sa), sname(sb));
    return PlcProblem{
        kind,
        fmt::format("{} {} near {}; expected facets to meet only in shared vertices and edges "
                    "(define the intersection curve and split the surfaces along it, paper figure 2)",
                    surf, what, fmt_point(where)),
        where, sa == sb ? std::vector<int>{sa} : std::vector<int>{sa, sb}};
  };
  // The narrow phase on the broad phase's threads: each worker tests the pairs it finds and keeps
  // the problems with their pair; they are reported in the order of the pairs, so the result does
  // not depend on the thread count or on the broad phase that found them.
  const unsigned nthreads = worker_threads(6 * live.size());
  struct Found {
    std::pair<Index, Index> pair;
    PlcProblem problem;
  };
  std::vector<std::vector<Found>> found(nthreads);
  std::vector<std::vector<FacetGap>> gaps(nthreads);
  std::vector<size_t> pairs(nthreads, 0), full(nthreads, 0);
  auto visit = [&](Index i, Index j, unsigned w) {
    const Index ta = std::min(live[i], live[j]), tb = std::max(live[i], live[j]);
    if (grow > 0) {
      if (auto g = near.candidate(ta, tb)) gaps[w].push_back(*g);
      const Box3 &a = tight[i], &b = tight[j];
      if (a.lo[0] > b.hi[0] || b.lo[0] > a.hi[0] || a.lo[1] > b.hi[1] || b.lo[1] > a.hi[1] ||
          a.lo[2] > b.hi[2] || b.lo[2] > a.hi[2])
        return;  // only near
    }
    ++pairs[w];
    if (no_problem_quickly(P, T[ta], T[tb])) return;
    ++full[w];
    if (auto p = test_pair(ta, tb)) found[w].push_back({{ta, tb}, std::move(*p)});
  };
  const std::vector<Box3>& boxes3 = grow > 0 ? grown : tight;
  if (!for_each_box_pair(boxes3, nthreads, visit)) {
    std::vector<Box> boxes;
    boxes.reserve(live.size());
    for (size_t i = 0; i < live.size(); ++i) {
      const Box3& b = boxes3[i];
      boxes.emplace_back(CGAL::Bbox_3(b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2]),
                         static_cast<Index>(i));
    }
    std::vector<std::pair<Index, Index>> candidates;
    CGAL::box_self_intersection_d(
        boxes.begin(), boxes.end(),
        [&](const Box& a, const Box& b) { candidates.emplace_back(a.info(), b.info()); }, kBoxCutoff);
    const size_t nt = std::min<size_t>(nthreads, candidates.size() / 4096 + 1);
    // jthreads: if starting one fails (EAGAIN under a memory limit), the started ones are joined
    // while the exception leaves, instead of std::terminate() on a joinable std::thread.
    auto work = [&](size_t w) {
      const size_t lo = candidates.size() * w / nt, hi = candidates.size() * (w + 1) / nt;
      for (size_t c = lo; c < hi; ++c)
        visit(candidates[c].first, candidates[c].second, static_cast<unsigned>(w));
    };
    std::vector<std::jthread> pool;
    for (size_t w = 1; w < nt; ++w) pool.emplace_back(work, w);
    work(0);  // on this thread
    for (auto& t : pool) t.join();
  }
  std::vector<Found> all;
  for (size_t w = 0; w < nthreads; ++w) {
    res.pairs_tested += pairs[w];
    res.pairs_tested_fully += full[w];
    for (auto& f : found[w]) all.push_back(std::move(f));
  }
  std::sort(all.begin(), all.end(), [](const Found& a, const Found& b) { return a.pair < b.pair; });
  for (auto& f : all) report(std::move(f.problem));
  std::vector<FacetGap> near_candidates;
  for (auto& g : gaps) near_candidates.insert(near_candidates.end(), g.begin(), g.end());
  lap(res.narrow_s);
  // Near contacts: facets of surfaces that do not meet there (no shared vertex; on one surface, far
  // apart on it) closer than the tolerance. They pass the exact checks above, but a mesh between
  // them needs tets thinner than the tolerance, where rounding decides which side a point is on.
  for (const FacetGap& g : near.decide(std::move(near_candidates))) {
    // Corners within the tolerance are already the duplicate points above: their cause, not a second problem.
    bool duplicate = false;
    for (Index u : T[g.tri_a])
      for (Index w : T[g.tri_b]) duplicate |= distance(P[u], P[w]) <= tol;
    if (duplicate) continue;
    const std::string surf =
        g.surface_a == g.surface_b
            ? fmt::format("two facets of surface '{}' that lie far apart on it", sname(g.surface_a))
            : fmt::format("surfaces '{}' and '{}'", sname(g.surface_a), sname(g.surface_b));
    report(
        {PlcProblemKind::NearContact,
         fmt::format("{} come within {:.3g} m of each other near {} without meeting, closer than the "
                     "tolerance {:g} m (mesh.tolerance); expected surfaces that do not meet to stay at least "
                     "the tolerance apart (move them apart, or let them meet along a curve of the model)",
                     surf, g.gap_m, fmt_point(g.where()), tol),
         g.where(),
         g.surface_a == g.surface_b ? std::vector<int>{g.surface_a}
                                    : std::vector<int>{g.surface_a, g.surface_b},
         g.gap_m});
  }
  lap(res.near_s);
  for (const auto& [key, n] : per_key) {
    if (listed_of_key[key] == n) continue;  // all listed
    const PlcProblem& f = first_of_key[key];
    std::string where;
    for (int s : f.surfaces) where += (where.empty() ? "'" : " and '") + sname(s) + "'";
    res.problems.push_back({f.kind,
                            fmt::format("... {} {} problems in all{}{}", n, to_string(f.kind),
                                        where.empty() ? "" : " between ", where),
                            f.where, f.surfaces, f.gap_m});
  }
  return res;
}

}  // namespace sbrm
