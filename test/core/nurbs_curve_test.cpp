#include "core/nurbs_curve.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <random>

#include "core/error.hpp"

namespace sbrm {
namespace {

using std::numbers::pi;

// Rational quadratic quarter circle of radius R centred at c, in the plane z = c.z.
NurbsCurve quarter_circle(double R, Vec3 c = {}) {
  return NurbsCurve(2, {c + Vec3{R, 0, 0}, c + Vec3{R, R, 0}, c + Vec3{0, R, 0}}, {1.0, std::sqrt(0.5), 1.0});
}

// Paper curve c1 (data/paper/model.yaml): quadratic, 6 control points, knots 0 0 0 1/3 1/2 2/3 1 1 1.
NurbsCurve paper_c1() {
  return NurbsCurve(2, {{0, 0, 10}, {200, 0, 20}, {400, 0, 50}, {600, 0, 40}, {800, 0, 70}, {1000, 0, 0}}, {},
                    {0, 0, 0, 1.0 / 3, 0.5, 2.0 / 3, 1, 1, 1});
}

TEST(NurbsCurve, SplitPiecesAreTheCurveOnTheirRanges) {
  // A rational quadratic (a quarter circle, weights 1, 1/sqrt 2, 1) and the paper's c1 (degree 2,
  // interior knots 1/3, 1/2, 2/3), split inside a span and at a knot.
  const double w = std::sqrt(0.5);
  const NurbsCurve arc(2, {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {1, w, 1});
  const NurbsCurve c1(2, {{0, 0, 10}, {200, 0, 20}, {400, 0, 50}, {600, 0, 40}, {800, 0, 70}, {1000, 0, 0}},
                      {}, {0, 0, 0, 1.0 / 3, 0.5, 2.0 / 3, 1, 1, 1});
  for (const auto& [curve, u] : {std::pair{&arc, 0.3}, std::pair{&c1, 0.41}, std::pair{&c1, 0.5}}) {
    const auto [left, right] = curve->split(u);
    EXPECT_EQ(left.u_min(), curve->u_min());
    EXPECT_EQ(left.u_max(), u);
    EXPECT_EQ(right.u_min(), u);
    EXPECT_EQ(right.u_max(), curve->u_max());
    EXPECT_EQ(left.start(), curve->start());
    EXPECT_EQ(right.end(), curve->end());
    EXPECT_NEAR(distance(left.end(), curve->point(u)), 0, 1e-12);
    EXPECT_EQ(left.end(), right.start());
    for (int k = 0; k <= 20; ++k) {
      const double a = curve->u_min() + (u - curve->u_min()) * k / 20, b = u + (curve->u_max() - u) * k / 20;
      EXPECT_NEAR(distance(left.point(a), curve->point(a)), 0, 1e-9);
      EXPECT_NEAR(distance(right.point(b), curve->point(b)), 0, 1e-9);
    }
    EXPECT_NEAR(left.length() + right.length(), curve->length(), 1e-9 * curve->length());
  }
  EXPECT_THROW(c1.split(0.0), Error);
}

TEST(NurbsCurve, QuarterCircleLiesOnCircle) {
  for (double R : {1e-3, 1.0, 250.0, 1e5}) {
    // Centre offset in proportion to R: a centre far away would measure the rounding of its
    // coordinates (|c| * eps), not the curve.
    const Vec3 c = R * Vec3{0.4, -0.8, 0.2};
    const NurbsCurve q = quarter_circle(R, c);
    EXPECT_TRUE(q.is_rational());
    for (int i = 0; i <= 1000; ++i) {
      const double u = i / 1000.0;
      const Vec3 p = q.point(u);
      EXPECT_NEAR(distance(p, c) / R, 1.0, 1e-12) << "R=" << R << " u=" << u;
      EXPECT_DOUBLE_EQ(p.z, c.z);
    }
  }
}

TEST(NurbsCurve, QuarterCircleArcLength) {
  for (double R : {1.0, 250.0, 1e4}) {
    const NurbsCurve q = quarter_circle(R);
    EXPECT_NEAR(q.length(), pi * R / 2, 1e-10 * pi * R / 2) << "R=" << R;
    // Partial lengths: the arc from angle 0 to the point at u has length R * angle.
    for (double u : {0.1, 0.37, 0.5, 0.93}) {
      const Vec3 p = q.point(u);
      const double angle = std::atan2(p.y, p.x);
      EXPECT_NEAR(q.arc_length(0, u), R * angle, 1e-10 * R) << "u=" << u;
    }
  }
}

TEST(NurbsCurve, SamplesByCountAreEquallySpacedAlongArc) {
  const double R = 100;
  const NurbsCurve q = quarter_circle(R);
  const auto u = q.params_by_count(9);
  ASSERT_EQ(u.size(), 9u);
  EXPECT_EQ(u.front(), q.u_min());
  EXPECT_EQ(u.back(), q.u_max());
  for (int i = 0; i < 9; ++i) {
    const Vec3 p = q.point(u[i]);
    EXPECT_NEAR(std::atan2(p.y, p.x), (pi / 2) * i / 8, 1e-12) << i;
  }
}

TEST(NurbsCurve, SamplesByLengthRespectTarget) {
  const NurbsCurve c = paper_c1();
  const double h = 37.0;
  const auto u = c.params_by_length(h);
  const int segments = static_cast<int>(u.size()) - 1;
  EXPECT_EQ(segments, static_cast<int>(std::ceil(c.length() / h)));
  for (int i = 0; i < segments; ++i) {
    EXPECT_LE(c.arc_length(u[i], u[i + 1]), h * (1 + 1e-12));
    EXPECT_NEAR(c.arc_length(u[i], u[i + 1]), c.length() / segments, 1e-9 * c.length());
  }
}

TEST(NurbsCurve, BasisFunctionsSumToOneAndAreNonNegative) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0, 1);
  for (int p = 1; p <= 6; ++p) {
    const int n = p + 5;
    std::vector<Vec3> ctrl(n);
    for (int i = 0; i < n; ++i) ctrl[i] = {double(i), uni(rng), uni(rng)};
    const NurbsCurve c(p, ctrl);
    for (int k = 0; k < 200; ++k) {
      const double u = k == 0 ? 0.0 : (k == 1 ? 1.0 : uni(rng));
      const int span = c.find_span(u);
      double N[NurbsCurve::kMaxDegree + 1];
      c.basis_functions(span, u, N);
      double sum = 0;
      for (int j = 0; j <= p; ++j) {
        EXPECT_GE(N[j], -1e-15);
        sum += N[j];
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << "p=" << p << " u=" << u;
      // Derivatives of a partition of unity sum to zero.
      std::array<std::array<double, NurbsCurve::kMaxDegree + 1>, 3> d;
      c.basis_derivatives(span, u, 2, d);
      double s1 = 0, s2 = 0;
      for (int j = 0; j <= p; ++j) {
        s1 += d[1][j];
        s2 += d[2][j];
        EXPECT_NEAR(d[0][j], N[j], 1e-14);
      }
      EXPECT_NEAR(s1, 0.0, 1e-10 * n * n);
      EXPECT_NEAR(s2, 0.0, 1e-8 * n * n * n);
    }
  }
}

TEST(NurbsCurve, DerivativesAgreeWithCentralDifferences) {
  std::vector<NurbsCurve> curves = {paper_c1(), quarter_circle(50.0)};
  // A rational cubic with uneven weights and a double interior knot.
  curves.emplace_back(3, std::vector<Vec3>{{0, 0, 0}, {1, 2, 0}, {3, 3, 1}, {4, 1, 2}, {6, 0, 1}, {7, 2, 0}},
                      std::vector<double>{1, 0.5, 2, 1.5, 0.8, 1},
                      std::vector<double>{0, 0, 0, 0, 0.4, 0.4, 1, 1, 1, 1});
  for (const auto& c : curves) {
    const double h = 1e-5 * (c.u_max() - c.u_min());
    for (double u : {0.05, 0.21, 0.45, 0.6, 0.77, 0.95}) {
      // stay off knots, where the second derivative may jump
      const auto d = c.derivatives(u);
      EXPECT_EQ(d[0], c.point(u));
      const Vec3 fd1 = (c.point(u + h) - c.point(u - h)) / (2 * h);
      const Vec3 fd2 = (c.point(u + h) - 2 * c.point(u) + c.point(u - h)) / (h * h);
      const double s1 = std::max(1.0, norm(d[1])), s2 = std::max(1.0, norm(d[2]));
      EXPECT_LT(norm(d[1] - fd1) / s1, 1e-7) << "u=" << u;
      EXPECT_LT(norm(d[2] - fd2) / s2, 1e-3) << "u=" << u;
    }
  }
}

TEST(NurbsCurve, EndsAreTheEndControlPoints) {
  const NurbsCurve c = paper_c1();
  EXPECT_EQ(c.point(c.u_min()), (Vec3{0, 0, 10}));
  EXPECT_EQ(c.point(c.u_max()), (Vec3{1000, 0, 0}));
}

TEST(NurbsCurve, ReversedRunsTheOtherWay) {
  const NurbsCurve c = paper_c1();
  const NurbsCurve r = c.reversed();
  for (double u : {0.0, 0.1, 0.333, 0.5, 0.9, 1.0})
    EXPECT_LT(distance(r.point(1 - u), c.point(u)), 1e-12 * 1000);
  EXPECT_NEAR(r.length(), c.length(), 1e-10 * c.length());
}

TEST(NurbsCurve, ClosestPointOnCircleIsRadialProjection) {
  const double R = 10;
  const NurbsCurve q = quarter_circle(R);
  for (double a : {0.1, 0.5, 1.0, 1.4}) {
    for (double r : {0.5, 9.0, 10.0, 14.0}) {
      const Vec3 p{r * std::cos(a), r * std::sin(a), 3.0};
      const CurveProjection cp = q.closest_point(p);
      EXPECT_NEAR(cp.point.x, R * std::cos(a), 1e-9);
      EXPECT_NEAR(cp.point.y, R * std::sin(a), 1e-9);
      EXPECT_NEAR(cp.distance, std::hypot(r - R, 3.0), 1e-9);
    }
  }
  // Beyond the end, the end point is the closest.
  const CurveProjection end = q.closest_point({-5, 20, 0});
  EXPECT_NEAR(end.u, q.u_max(), 1e-12);
}

TEST(NurbsCurve, ClampedUniformKnots) {
  EXPECT_EQ(NurbsCurve::clamped_uniform_knots(2, 4), (std::vector<double>{0, 0, 0, 0.5, 1, 1, 1}));
  EXPECT_EQ(NurbsCurve::clamped_uniform_knots(3, 4), (std::vector<double>{0, 0, 0, 0, 1, 1, 1, 1}));
}

TEST(NurbsCurve, RejectsInconsistentDefinitions) {
  using ::testing::HasSubstr;
  using ::testing::ThrowsMessage;
  const std::vector<Vec3> four(4, Vec3{});
  EXPECT_THAT([&] { NurbsCurve(4, four); },
              ThrowsMessage<InvalidInput>(HasSubstr("at least 5 control points")));
  EXPECT_THAT(
      [&] {
        NurbsCurve(2, four, {1, 1, 0, 1});
      },
      ThrowsMessage<InvalidInput>(HasSubstr("not positive")));
  EXPECT_THAT(
      [&] {
        NurbsCurve(2, four, {}, {0, 0, 0, 1, 1, 1});
      },
      ThrowsMessage<InvalidInput>(HasSubstr("expected 7")));
  EXPECT_THAT(
      [&] {
        NurbsCurve(2, four, {}, {0, 0, 0, 0.6, 0.5, 1, 1});
      },
      ThrowsMessage<InvalidInput>(HasSubstr("decreases")));
}

}  // namespace
}  // namespace sbrm

// issue #7 (fuzzer): a control point far outside any model (1e166 m) overflows the speed; the
// length is infinite at once instead of after 2^16 subdivisions of every span (0.3 s per curve).
TEST(NurbsCurve, OverflowingSpeedGivesInfiniteLengthQuickly) {
  const auto t0 = std::chrono::steady_clock::now();
  double length = 0;
  for (int i = 0; i < 100; ++i)
    length = sbrm::NurbsCurve(2, {{0, 0, 0}, {50, 0, 1e166}, {100, 0, 0}}).length();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(std::isfinite(length));
  EXPECT_LT(seconds, 2.0) << "100 curves took " << seconds << " s";
}
