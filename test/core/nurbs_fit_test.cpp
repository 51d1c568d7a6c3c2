#include "core/nurbs_fit.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"

namespace sbrm {
namespace {

// Horizon picks along a smooth line (not a polynomial, so fits are approximations).
std::vector<Vec3> picks(int n) {
  std::vector<Vec3> q(n);
  for (int i = 0; i < n; ++i) {
    const double x = 1000.0 * i / (n - 1) + 13.0 * std::sin(0.7 * i);  // uneven spacing
    q[i] = {x, 0.2 * x, 300 + 40 * std::sin(x / 200) + 10 * std::cos(x / 90)};
  }
  return q;
}

TEST(NurbsFit, CentripetalParametersAreSquareRootChordFractions) {
  const std::vector<Vec3> q = {{0, 0, 0}, {1, 0, 0}, {5, 0, 0}, {14, 0, 0}};
  const auto t = fit_parameters(q, Parametrisation::Centripetal);
  // sqrt of chords: 1, 2, 3 -> total 6
  EXPECT_DOUBLE_EQ(t[0], 0.0);
  EXPECT_NEAR(t[1], 1.0 / 6, 1e-15);
  EXPECT_NEAR(t[2], 3.0 / 6, 1e-15);
  EXPECT_DOUBLE_EQ(t[3], 1.0);
  const auto c = fit_parameters(q, Parametrisation::ChordLength);
  EXPECT_NEAR(c[1], 1.0 / 14, 1e-15);
  EXPECT_NEAR(c[2], 5.0 / 14, 1e-15);
}

TEST(NurbsFit, InterpolationPassesThroughEveryPoint) {
  for (int p : {1, 2, 3, 5}) {
    for (auto kind : {Parametrisation::Centripetal, Parametrisation::ChordLength, Parametrisation::Uniform}) {
      const auto q = picks(17);
      const NurbsCurve c = interpolate_curve(q, p, kind);
      EXPECT_EQ(c.degree(), p);
      EXPECT_EQ(c.num_control_points(), 17);
      const auto t = fit_parameters(q, kind);
      for (size_t k = 0; k < q.size(); ++k)
        EXPECT_LT(distance(c.point(t[k]), q[k]), 1e-9) << "p=" << p << " k=" << k;
    }
  }
}

TEST(NurbsFit, InterpolationReproducesAPolynomialCurve) {
  // Points on a quadratic parabola: a quadratic interpolant is the parabola itself, whatever the
  // parameters (the B-spline space contains it only for uniform parameters in general, so use a
  // straight line, which every degree reproduces for any parametrisation).
  std::vector<Vec3> q;
  for (double s : {0.0, 0.3, 1.1, 2.0, 2.2, 4.0}) q.push_back({s, 2 * s, -s});
  const NurbsCurve c = interpolate_curve(q, 3);
  for (double u = 0; u <= 1; u += 0.01) {
    const Vec3 p = c.point(u);
    EXPECT_NEAR(p.y, 2 * p.x, 1e-12);
    EXPECT_NEAR(p.z, -p.x, 1e-12);
  }
}

TEST(NurbsFit, LeastSquaresRecoversTheSampledCurve) {
  // A known quadratic B-spline, sampled at m uniform parameters. With the uniform
  // parametrisation the fit uses exactly these parameters, and its knots (eq. 9.69) depend only
  // on them, so the truth is built on the fit's own knots: then the truth lies in the fit's space
  // and least squares must return it exactly (noiseless) or to within the noise (noisy).
  const int m = 400;
  std::vector<Vec3> q0(m);
  for (int k = 0; k < m; ++k) q0[k] = {static_cast<double>(k), 0, 0};
  const std::vector<double> U = approximate_curve(q0, 2, 6, Parametrisation::Uniform).knots();
  const NurbsCurve truth(
      2, {{0, 0, 300}, {150, 0, 350}, {350, 0, 280}, {600, 0, 330}, {800, 0, 260}, {1000, 0, 300}}, {}, U);
  std::vector<Vec3> exact, noisy;
  for (int k = 0; k < m; ++k) {
    const Vec3 p = truth.point(static_cast<double>(k) / (m - 1));
    const double noise = (k == 0 || k == m - 1) ? 0.0 : 0.01 * std::sin(12.9898 * k * k);  // 1 cm
    exact.push_back(p);
    noisy.push_back(p + Vec3{0, 0, noise});
  }
  const NurbsCurve fit = approximate_curve(exact, 2, 6, Parametrisation::Uniform);
  EXPECT_EQ(fit.knots(), U);
  for (int i = 0; i < 6; ++i)
    EXPECT_LT(distance(fit.control_points()[i], truth.control_points()[i]), 1e-9) << i;

  const NurbsCurve nfit = approximate_curve(noisy, 2, 6, Parametrisation::Uniform);
  EXPECT_EQ(nfit.point(0), noisy.front());
  EXPECT_EQ(nfit.point(1), noisy.back());
  double worst = 0;
  for (int k = 0; k <= 400; ++k)
    worst = std::max(worst, distance(nfit.point(k / 400.0), truth.point(k / 400.0)));
  EXPECT_LT(worst, 0.01);  // within the sampling error (the noise amplitude)

  // With the default centripetal parametrisation the fit's parameters are not the truth's, so
  // it converges geometrically: on a smooth arc (one Bezier span, no kinks) the distance of the
  // truth from the fit falls with more control points.
  const NurbsCurve arc(2, {{0, 0, 300}, {500, 0, 400}, {1000, 0, 280}});
  std::vector<Vec3> picks;
  for (int k = 0; k < m; ++k) picks.push_back(arc.point(static_cast<double>(k) / (m - 1)));
  auto residual = [&](const NurbsCurve& c) {
    double r = 0;
    for (int k = 0; k <= 200; ++k) r = std::max(r, c.closest_point(arc.point(k / 200.0)).distance);
    return r;
  };
  const double r6 = residual(approximate_curve(picks, 2, 6)), r24 = residual(approximate_curve(picks, 2, 24));
  EXPECT_LT(r24, r6);
  EXPECT_LT(r24, 1e-3);
}

TEST(NurbsFit, LeastSquaresWithAsManyControlPointsAsPointsInterpolates) {
  const auto q = picks(8);
  const NurbsCurve c = approximate_curve(q, 2, 8);
  const auto t = fit_parameters(q, Parametrisation::Centripetal);
  for (size_t k = 0; k < q.size(); ++k) EXPECT_LT(distance(c.point(t[k]), q[k]), 1e-9);
}

TEST(NurbsFit, RejectsBadInput) {
  using ::testing::HasSubstr;
  using ::testing::ThrowsMessage;
  const std::vector<Vec3> dup = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_THAT([&] { interpolate_curve(dup, 2); }, ThrowsMessage<InvalidInput>(HasSubstr("coincide")));
  EXPECT_THAT([&] { interpolate_curve(picks(2), 2); },
              ThrowsMessage<InvalidInput>(HasSubstr("at least 3 points")));
  EXPECT_THAT([&] { approximate_curve(picks(5), 2, 7); },
              ThrowsMessage<InvalidInput>(HasSubstr("at least as many points")));
}

}  // namespace
}  // namespace sbrm
