#include "core/quality.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace sbrm {
namespace {

TEST(Quality, RegularTetHasTheKnownValues) {
  // Regular tet of edge 2 on alternate cube corners.
  const Vec3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
  const TetQuality q = tet_quality(a, b, c, d);
  const double edge = 2 * std::sqrt(2.0);
  EXPECT_NEAR(std::abs(q.volume), edge * edge * edge / (6 * std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(q.aspect_ratio, std::sqrt(1.5), 1e-12);     // 1.2247, TetGen's equilateral value
  EXPECT_NEAR(q.radius_edge, std::sqrt(6.0) / 4, 1e-12);  // 0.6124
  for (double ang : q.dihedral_deg) EXPECT_NEAR(ang, std::acos(1.0 / 3) * 180 / std::numbers::pi, 1e-10);
}

TEST(Quality, TrirectangularCorner) {
  // The corner tet (0, e1, e2, e3): three right dihedral angles at the edges from the origin,
  // and three of acos(1/sqrt(3)) = 54.7356 degrees at the far edges.
  const TetQuality q = tet_quality({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1});
  EXPECT_NEAR(q.volume, 1.0 / 6, 1e-15);
  for (int e = 0; e < 3; ++e) EXPECT_NEAR(q.dihedral_deg[e], 90.0, 1e-10);
  for (int e = 3; e < 6; ++e)
    EXPECT_NEAR(q.dihedral_deg[e], std::acos(1 / std::sqrt(3.0)) * 180 / std::numbers::pi, 1e-10);
  // Longest edge sqrt 2, largest face sqrt(3)/2: aspect = sqrt2 * (sqrt3/2) / (3 * 1/6) = sqrt 6.
  EXPECT_NEAR(q.aspect_ratio, std::sqrt(6.0), 1e-12);
  // Circumradius sqrt(3)/2, shortest edge 1.
  EXPECT_NEAR(q.radius_edge, std::sqrt(3.0) / 2, 1e-12);
}

TEST(Quality, DihedralAnglesOfEveryTetSumBetween2PiAnd3Pi) {
  // Known bound: the six dihedral angles of any tet sum to between 2 pi and 3 pi.
  const Vec3 pts[6] = {{0, 0, 0}, {3, 0.2, 0}, {0.5, 2, 0.1}, {1, 1, 4}, {2, 2, 0.05}, {-1, 0.5, 0.3}};
  for (int i = 0; i < 3; ++i) {
    const TetQuality q = tet_quality(pts[i], pts[i + 1], pts[i + 2], pts[i + 3]);
    double sum = 0;
    for (double a : q.dihedral_deg) sum += a;
    EXPECT_GT(sum, 360.0);
    EXPECT_LT(sum, 540.0);
  }
}

TEST(Quality, MeshSummaryAndRegionVolumes) {
  // A unit cube as 6 tets around the diagonal (0,0,0)-(1,1,1), two regions.
  TetMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  m.tets = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
  for (auto& t : m.tets)
    if (tet_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0) std::swap(t[2], t[3]);
  m.tet_region = {0, 0, 0, 1, 1, 1};
  m.region_names = {"a", "b"};
  check_invariants(m);
  const MeshQuality q = measure_quality(m);
  EXPECT_NEAR(q.volume_total, 1.0, 1e-15);
  EXPECT_NEAR(q.regions[0].volume, 0.5, 1e-15);
  EXPECT_EQ(q.regions[1].tets, 3u);
  EXPECT_EQ(q.aspect_hist.total, 6u);
  EXPECT_EQ(q.dihedral_hist.total, 36u);
  EXPECT_GT(q.dihedral_min, 0);
}

}  // namespace
}  // namespace sbrm

namespace sbrm {
namespace {

TEST(Histogram, UniformAndGeneralEdgesAgree) {
  std::vector<double> v;
  for (int i = 0; i < 10000; ++i) v.push_back(std::fmod(i * 0.7373, 13.0) - 1.0);  // -1 .. 12
  v.push_back(INFINITY);
  v.push_back(2.0);  // exactly on an edge
  const Histogram u = make_histogram(v, linear_edges(0.0, 10.0, 20));
  std::vector<double> e = linear_edges(0.0, 10.0, 20);
  e[20] += 1e-9;  // no longer uniform: the general path
  const Histogram g = make_histogram(v, e);
  EXPECT_EQ(u.counts, g.counts);
  EXPECT_EQ(u.below, g.below);
  size_t sum = u.below;
  for (size_t c : u.counts) sum += c;
  EXPECT_EQ(sum, v.size());
}

}  // namespace
}  // namespace sbrm
