// Exact predicates behind a plain interface (exact_predicates.hpp): the one CGAL translation unit
// of the PLC's topology (plc.cpp) and the wells (wells.cpp), predicates and exact rationals only.

#include "meshing/exact_predicates.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Exact_rational.h>

#include <algorithm>

namespace sbrm::exact {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Q = CGAL::Exact_rational;

K::Point_3 cg(const Vec3& p) { return {p.x, p.y, p.z}; }
K::Point_2 xy(const Vec3& p) { return {p.x, p.y}; }

// The plane of triangle (a, b, c) over the vertical line through s: the height h above s of the
// point where the line meets it, and the gradient (gx, gy) of its height z(x, y). Exact.
struct Plane {
  Q h, gx, gy;
};
Plane plane_at(const Vec3& s, const Triangle& t) {
  const Vec3 &a = t[0], &b = t[1], &c = t[2];
  const Q bx = Q(b.x) - a.x, by = Q(b.y) - a.y, bz = Q(b.z) - a.z;
  const Q cx = Q(c.x) - a.x, cy = Q(c.y) - a.y, cz = Q(c.z) - a.z;
  const Q sx = Q(s.x) - a.x, sy = Q(s.y) - a.y;
  const Q d = bx * cy - cx * by;
  // Barycentric coordinates of s's projection: l1 (of b) and l2 (of c), times d.
  const Q l1 = sx * cy - cx * sy, l2 = bx * sy - sx * by;
  return {((Q(a.z) - s.z) * d + l1 * bz + l2 * cz) / d, (bz * cy - cz * by) / d, (cz * bx - bz * cx) / d};
}

}  // namespace

int orientation(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  return static_cast<int>(CGAL::orientation(cg(p), cg(q), cg(r), cg(s)));
}

int coplanar_orientation(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  return static_cast<int>(CGAL::coplanar_orientation(cg(p), cg(q), cg(r), cg(s)));
}

bool collinear(const Vec3& p, const Vec3& q, const Vec3& r) { return CGAL::collinear(cg(p), cg(q), cg(r)); }

int orientation_xy(const Vec3& p, const Vec3& q, const Vec3& r) {
  return static_cast<int>(CGAL::orientation(xy(p), xy(q), xy(r)));
}

bool triangle_has_on(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  return K::Triangle_3(cg(p), cg(q), cg(r)).has_on(cg(s));
}

bool segment_meets_triangle(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q, const Vec3& r) {
  return CGAL::do_intersect(K::Segment_3(cg(a), cg(b)), K::Triangle_3(cg(p), cg(q), cg(r)));
}

std::vector<size_t> order_around_edge(const Vec3& pa, const Vec3& pb, const std::vector<Vec3>& corners) {
  const size_t n = corners.size();
  size_t ref = n;
  for (size_t i = 0; i < n && ref == n; ++i)
    if (!collinear(pa, pb, corners[i])) ref = i;
  auto half_of = [&](size_t i) {
    if (ref == n || collinear(pa, pb, corners[i])) return -1;
    const int o = orientation(pa, pb, corners[ref], corners[i]);
    if (o != 0) return o > 0 ? 0 : 1;
    return coplanar_orientation(pa, pb, corners[ref], corners[i]) > 0 ? 0 : 1;
  };
  std::vector<std::pair<int, size_t>> keyed;
  keyed.reserve(n);
  for (size_t i = 0; i < n; ++i) keyed.emplace_back(half_of(i), i);
  std::sort(keyed.begin(), keyed.end(), [&](const auto& x, const auto& y) {
    if (x.first != y.first) return x.first < y.first;
    if (x.first >= 0) {
      const int o = orientation(pa, pb, corners[x.second], corners[y.second]);
      if (o != 0) return o > 0;
    }
    return x.second < y.second;
  });
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = keyed[i].second;
  return order;
}

int compare_vertical_distance(const Vec3& s, const Triangle& t1, const Triangle& t2, int dx, int dy) {
  // |h| along the perturbed line, for an infinitesimal e: |h + dx gx e + dy gy e^2|, compared as
  // the lexicographic triple (h, dx gx, dy gy) times the sign of its first non-zero entry.
  auto key = [&](const Triangle& t) {
    const Plane p = plane_at(s, t);
    std::array<Q, 3> k{p.h, Q(dx) * p.gx, Q(dy) * p.gy};
    int sign = 0;
    for (const Q& x : k)
      if (sign == 0) sign = CGAL::sign(x);
    if (sign < 0)
      for (Q& x : k) x = -x;
    return k;
  };
  const auto k1 = key(t1), k2 = key(t2);
  for (int i = 0; i < 3; ++i)
    if (k1[i] != k2[i]) return k1[i] < k2[i] ? -1 : 1;
  return 0;
}

double vertical_distance(const Vec3& s, const Triangle& t) {
  return CGAL::to_double(CGAL::abs(plane_at(s, t).h));
}

}  // namespace sbrm::exact
