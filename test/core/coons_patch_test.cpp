#include "core/coons_patch.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace sbrm {
namespace {

NurbsCurve line(Vec3 a, Vec3 b) { return NurbsCurve(1, {a, b}); }

TEST(CoonsPatch, FourStraightLinesGiveTheBilinearSurface) {
  const Vec3 p00{0, 0, 0}, p10{10, 0, 2}, p01{1, 8, -3}, p11{12, 9, 7};
  // Given in a scrambled orientation: v=1 and u=0 run backwards.
  const CoonsPatch s({line(p00, p10), line(p11, p01), line(p01, p00), line(p10, p11)}, 1e-9);
  EXPECT_FALSE(s.reversed(kEdgeV0));
  EXPECT_TRUE(s.reversed(kEdgeV1));
  EXPECT_TRUE(s.reversed(kEdgeU0));
  EXPECT_FALSE(s.reversed(kEdgeU1));
  for (double u = 0; u <= 1.0001; u += 0.125)
    for (double v = 0; v <= 1.0001; v += 0.125) {
      const Vec3 b = (1 - u) * (1 - v) * p00 + u * (1 - v) * p10 + (1 - u) * v * p01 + u * v * p11;
      EXPECT_LT(distance(s.point(u, v), b), 1e-13) << u << " " << v;
    }
}

TEST(CoonsPatch, ReproducesItsBoundaryCurvesExactly) {
  const NurbsCurve c1(2, {{0, 0, 10}, {200, 0, 20}, {400, 0, 50}, {600, 0, 40}, {800, 0, 70}, {1000, 0, 0}},
                      {}, {0, 0, 0, 1.0 / 3, 0.5, 2.0 / 3, 1, 1, 1});
  const NurbsCurve c2(2, {{0, 500, 0}, {250, 500, 50}, {500, 500, 80}, {750, 500, 60}, {1000, 500, 0}}, {},
                      {0, 0, 0, 1.0 / 3, 2.0 / 3, 1, 1, 1});
  const NurbsCurve c3(2, {{0, 0, 10}, {0, 200, 0}, {0, 400, 50}, {0, 500, 0}}, {}, {0, 0, 0, 0.5, 1, 1, 1});
  const NurbsCurve c4(2, {{1000, 0, 0}, {1000, 150, 30}, {1000, 250, 30}, {1000, 400, 50}, {1000, 500, 0}},
                      {}, {0, 0, 0, 0.25, 0.75, 1, 1, 1});
  // u=1 edge given reversed: orientation must be found automatically.
  const CoonsPatch s({c1, c2, c3, c4.reversed()}, 1e-9);
  EXPECT_TRUE(s.reversed(kEdgeU1));
  for (int k = 0; k <= 100; ++k) {
    const double t = k / 100.0;
    EXPECT_EQ(s.point(t, 0), c1.point(t));
    EXPECT_EQ(s.point(t, 1), c2.point(t));
    EXPECT_EQ(s.point(0, t), c3.point(t));
    EXPECT_LT(distance(s.point(1, t), c4.point(t)), 1e-12 * 1000);
  }
  // The grid's boundary rows are the curves' points.
  const StructuredGrid g = s.grid(20, 20);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(g.at(i, 0), c1.point(i / 19.0));
    EXPECT_EQ(g.at(i, 19), c2.point(i / 19.0));
  }
}

TEST(CoonsPatch, ParallelArcsJoinedByLinesLieOnTheCylinder) {
  const double R = 150;
  const double w = std::sqrt(0.5);
  auto arc = [&](double z) { return NurbsCurve(2, {{R, 0, z}, {R, R, z}, {0, R, z}}, {1, w, 1}); };
  const CoonsPatch s({arc(0), arc(80), line({R, 0, 0}, {R, 0, 80}), line({0, R, 0}, {0, R, 80})}, 1e-9);
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) {
      const Vec3 p = s.point(i / 40.0, j / 40.0);
      EXPECT_NEAR(std::hypot(p.x, p.y) / R, 1.0, 1e-12);
      EXPECT_NEAR(p.z, 80.0 * j / 40.0, 1e-12 * 80);
    }
}

TEST(CoonsPatch, GridIsEquationThreeAtTheGridParameters) {
  const double w = std::sqrt(0.5);
  const NurbsCurve b(2, {{0, 0, 0}, {50, 0, 20}, {100, 0, 0}});
  const NurbsCurve t(2, {{0, 60, 5}, {50, 60, -10}, {100, 60, 5}}, {1, 3, 1});
  const NurbsCurve l(2, {{0, 0, 0}, {0, 30, 30}, {0, 60, 5}}, {1, w, 1});
  const NurbsCurve r(1, {{100, 0, 0}, {100, 60, 5}});
  const CoonsPatch s({b, t, l, r}, 1e-9);
  const StructuredGrid g = s.grid(13, 7);
  ASSERT_EQ(g.points.size(), 13u * 7u);
  EXPECT_EQ(g.num_quads(), 12u * 6u);
  for (int j = 0; j < 7; ++j)
    for (int i = 0; i < 13; ++i) EXPECT_LT(distance(g.at(i, j), s.point(i / 12.0, j / 6.0)), 1e-12 * 100);
}

TEST(CoonsPatch, CornerMismatchNamesTheCornerAndGap) {
  using ::testing::AllOf;
  using ::testing::HasSubstr;
  using ::testing::ThrowsMessage;
  EXPECT_THAT(
      [] {
        CoonsPatch({line({0, 0, 0}, {10, 0, 0}), line({0, 10, 0}, {10, 10, 0}), line({0, 0, 0}, {0, 10, 0}),
                    line({10, 0, 0.5}, {10, 10, 0})},
                   1e-3, {"south", "north", "west", "east"});
      },
      ThrowsMessage<InvalidInput>(AllOf(HasSubstr("corner (u=1,v=0)"), HasSubstr("'south'"),
                                        HasSubstr("'east'"), HasSubstr("gap of 0.5 m"))));
}

}  // namespace
}  // namespace sbrm
