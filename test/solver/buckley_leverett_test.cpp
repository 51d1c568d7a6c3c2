#include "solver/buckley_leverett.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "solver/relperm.hpp"

namespace sbrm {
namespace {

TEST(BrooksCorey, LambdaTwoIsThePapersLaw) {
  const BrooksCorey bc{0.2, 2.0};
  for (double sw : {0.2, 0.3, 0.55, 0.8, 1.0}) {
    const double se = (sw - 0.2) / 0.8;
    EXPECT_NEAR(bc.krw(sw), std::pow(se, 4), 1e-15);                      // eq. (8)
    EXPECT_NEAR(bc.kro(sw), (1 - se) * (1 - se) * (1 - se * se), 1e-15);  // eq. (9)
  }
  for (double sw : {0.25, 0.5, 0.9}) {
    const double h = 1e-6;
    EXPECT_NEAR(bc.dkrw(sw), (bc.krw(sw + h) - bc.krw(sw - h)) / (2 * h), 1e-8);
    EXPECT_NEAR(bc.dkro(sw), (bc.kro(sw + h) - bc.kro(sw - h)) / (2 * h), 1e-8);
  }
}

TEST(BuckleyLeverett, QuadraticRelpermHasTheKnownFront) {
  // krw = S^2, kro = (1-S)^2, equal viscosities, S_i = 0: f = S^2 / (S^2 + (1-S)^2); the tangent
  // from the origin touches at S_f = 1/sqrt(2), where f'(S_f) = f(S_f)/S_f = (1 + sqrt 2)/2.
  BuckleyLeverettCase c;
  c.krw = [](double s) { return s * s; };
  c.kro = [](double s) { return (1 - s) * (1 - s); };
  c.velocity = 1e-5;
  c.porosity = 0.2;
  const BuckleyLeverett bl(c);
  EXPECT_NEAR(bl.front_saturation(), 1 / std::sqrt(2.0), 1e-7);
  const double t = 1e5;
  EXPECT_NEAR(bl.front_position(t), 1e-5 * t / 0.2 * (1 + std::sqrt(2.0)) / 2, 1e-6);
  // Behind the front, x(S) = v t f'(S) / phi.
  for (double s : {0.75, 0.8, 0.9, 0.95}) {
    const double df = 2 * s * (1 - s) / std::pow(s * s + (1 - s) * (1 - s), 2);
    const double x = 1e-5 * t / 0.2 * df;
    EXPECT_NEAR(bl.saturation(x, t), s, 1e-6) << s;
  }
  EXPECT_EQ(bl.saturation(bl.front_position(t) * 1.01, t), 0.0);
}

TEST(BuckleyLeverett, MassBalanceOfTheProfile) {
  // Water in place behind the front equals the injected volume: phi * int (S - S_i) dx = v t.
  const BrooksCorey bc{0.0, 2.0};
  BuckleyLeverettCase c;
  c.krw = [&](double s) { return bc.krw(s); };
  c.kro = [&](double s) { return bc.kro(s); };
  c.velocity = 9.87e-6;
  c.porosity = 0.2;
  const BuckleyLeverett bl(c);
  const double t = 5e5, xf = bl.front_position(t);
  const int n = 200000;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += bl.saturation((i + 0.5) * xf / n, t) * xf / n;
  EXPECT_NEAR(0.2 * sum, 9.87e-6 * t, 2e-3 * 9.87e-6 * t);
}

}  // namespace
}  // namespace sbrm
