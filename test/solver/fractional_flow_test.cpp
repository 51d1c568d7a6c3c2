// Mobilities, f_w and the slope table of the explicit step (solver/fractional_flow.hpp).
#include "solver/fractional_flow.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace sbrm {
namespace {

TEST(Mobility, FractionalFlowOfThePapersLaw) {
  // lambda = 2: krw = Se^4, kro = (1 - Se)^2 (1 - Se^2); f_w = (krw/mu_w) / (krw/mu_w + kro/mu_o).
  const Mobility mob{{0.2, 2.0}, 1e-3, 5e-3};
  for (double sw : {0.2, 0.35, 0.5, 0.8, 1.0}) {
    const double se = (sw - 0.2) / 0.8, krw = std::pow(se, 4), kro = (1 - se) * (1 - se) * (1 - se * se);
    EXPECT_NEAR(mob.total(sw), krw / 1e-3 + kro / 5e-3, 1e-9 * (1 + mob.total(sw)));
    EXPECT_NEAR(mob.fw(sw), (krw / 1e-3) / (krw / 1e-3 + kro / 5e-3), 1e-14);
  }
}

// |f_w'| sampled densely on [a, b] (central differences).
double sampled_max_slope(const Mobility& mob, double a, double b) {
  double worst = 0;
  const double h = 1e-7;
  for (int k = 0; k <= 20000; ++k) {
    const double s = std::clamp(a + (b - a) * k / 20000, mob.relperm.swi + h, 1 - h);
    worst = std::max(worst, std::abs(mob.fw(s + h) - mob.fw(s - h)) / (2 * h));
  }
  return worst;
}

TEST(FractionalFlowTable, BoundsTheSlopeAndIsTheLargestCellSecantNearby) {
  // Each cell's secant slope is f_w'(xi) at some xi of the cell (mean value theorem), so the
  // table's answer lies between the largest |f_w'| on [a, b] (it must bound the step) and 1.02
  // times the largest |f_w'| on [a, b] widened by two cells (the cells it looks at).
  const Mobility mob{{0.2, 2.0}, 1e-3, 1e-3};
  const int bins = 1000;
  const FractionalFlowTable table(mob, bins);
  const double w = 0.8 / bins;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    double a = u(rng), b = u(rng);
    if (trial % 4 == 0) b = a;  // a single saturation
    if (a > b) std::swap(a, b);
    const double bound = table.max_slope(a, b);
    EXPECT_GE(bound, sampled_max_slope(mob, a, b)) << a << " " << b;
    const double wide = sampled_max_slope(mob, std::max(0.2, a - 2 * w), std::min(1.0, b + 2 * w));
    EXPECT_LE(bound, 1.02 * wide * (1 + 1e-6)) << a << " " << b;
  }
  // The whole range: f_w rises from 0 to 1, so some slope is at least 1 / 0.8.
  EXPECT_GE(table.max_slope(0.2, 1.0), 1 / 0.8);
}

}  // namespace
}  // namespace sbrm
