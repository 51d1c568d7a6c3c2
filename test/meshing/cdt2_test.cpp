#include "meshing/cdt2.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace sbrm {
namespace {

double area(const TriMesh2& m, const std::array<Index, 3>& t) {
  const Point2 &a = m.points[t[0]], &b = m.points[t[1]], &c = m.points[t[2]];
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
}

// A 10 x 4 rectangle with an internal constraint from (3, 0) to (7, 4); with n > 1 every
// constraint is split into n pieces (as curve samples are).
Pslg2 rectangle(int n = 1) {
  Pslg2 g;
  g.points = {{0, 0}, {3, 0}, {10, 0}, {10, 4}, {7, 4}, {0, 4}};
  const std::vector<std::array<Index, 2>> seg = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}, {1, 4}};
  const std::vector<int> tag = {0, 0, 1, 2, 2, 3, 4};
  for (size_t s = 0; s < seg.size(); ++s) {
    Index prev = seg[s][0];
    for (int k = 1; k <= n; ++k) {
      Index next = seg[s][1];
      if (k < n) {
        const Point2 &a = g.points[seg[s][0]], &b = g.points[seg[s][1]];
        next = static_cast<Index>(g.points.size());
        g.points.push_back({a[0] + (b[0] - a[0]) * k / n, a[1] + (b[1] - a[1]) * k / n});
      }
      g.segments.push_back({prev, next});
      g.segment_tag.push_back(tag[s]);
      prev = next;
    }
  }
  return g;
}

TEST(Cdt2, CoversTheDomainAndKeepsConstraintsUnsplit) {
  const Pslg2 g = rectangle(8);
  const TriMesh2 m = constrained_delaunay(g, {.min_angle_deg = 20.0, .max_edge = 1.0});
  double total = 0;
  for (const auto& t : m.triangles) {
    const double a = area(m, t);
    EXPECT_GT(a, 0);  // counter-clockwise
    total += a;
  }
  EXPECT_NEAR(total, 40.0, 1e-12);
  // No Steiner point on any constraint: every new point is off every segment.
  for (size_t i = g.points.size(); i < m.points.size(); ++i)
    for (const auto& s : g.segments) {
      const Point2 &a = g.points[s[0]], &b = g.points[s[1]], &p = m.points[i];
      const double cr = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
      EXPECT_GT(std::abs(cr), 1e-12);
    }
  // Each constraint is an edge of the triangulation, unsplit.
  for (const auto& s : g.segments) {
    bool found = false;
    for (const auto& t : m.triangles)
      for (int k = 0; k < 3; ++k)
        found |= (t[k] == s[0] && t[(k + 1) % 3] == s[1]) || (t[k] == s[1] && t[(k + 1) % 3] == s[0]);
    EXPECT_TRUE(found) << s[0] << "-" << s[1];
  }
  EXPECT_GT(m.points.size(), g.points.size());  // the size criterion added points inside
}

TEST(Cdt2, FindsCrossingSegments) {
  Pslg2 g = rectangle();
  g.points.push_back({1, 3});
  g.points.push_back({9, 1});
  g.segments.push_back({6, 7});
  g.segment_tag.push_back(9);
  const auto c = find_crossing(g);
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(std::min(c->tag_a, c->tag_b), 4);
  EXPECT_EQ(std::max(c->tag_a, c->tag_b), 9);
  // (3,0)-(7,4) meets (1,3)-(9,1) at (5, 2)
  EXPECT_NEAR(c->point[0], 5.0, 1e-12);
  EXPECT_NEAR(c->point[1], 2.0, 1e-12);
  EXPECT_FALSE(find_crossing(rectangle()).has_value());
}

TEST(Cdt2, CollinearOverlapAtASharedEndIsACrossing) {
  Pslg2 g;
  g.points = {{0, 0}, {2, 0}, {1, 0}};
  g.segments = {{0, 1}, {0, 2}};
  g.segment_tag = {0, 1};
  EXPECT_TRUE(find_crossing(g).has_value());
}

}  // namespace
}  // namespace sbrm
