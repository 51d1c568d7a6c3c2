#include "solver/buckley_leverett.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace sbrm {

BuckleyLeverett::BuckleyLeverett(BuckleyLeverettCase c) : c_(std::move(c)) {
  SBRM_REQUIRE(c_.krw && c_.kro, "Buckley-Leverett needs both relative permeability laws");
  SBRM_REQUIRE(c_.mu_w > 0 && c_.mu_o > 0, "viscosities must be positive");
  SBRM_REQUIRE(c_.s_initial >= 0 && c_.s_initial < c_.s_max && c_.s_max <= 1,
               "saturations must satisfy 0 <= initial < max <= 1");
  SBRM_REQUIRE(c_.porosity > 0 && c_.porosity <= 1, "porosity must be in (0, 1]");
  // Welge: the front saturation maximises the chord slope (f(S) - f(Si)) / (S - Si).
  const double si = c_.s_initial, fi = fractional_flow(si);
  auto slope = [&](double s) { return (fractional_flow(s) - fi) / (s - si); };
  const int n = 4000;
  double best = c_.s_max, best_slope = slope(c_.s_max);
  for (int k = 1; k <= n; ++k) {
    const double s = si + (c_.s_max - si) * k / n;
    if (const double g = slope(s); g > best_slope) {
      best_slope = g;
      best = s;
    }
  }
  // Golden-section refinement around the best sample.
  double a = std::max(si + 1e-14, best - (c_.s_max - si) / n),
         b = std::min(c_.s_max, best + (c_.s_max - si) / n);
  const double r = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  for (int it = 0; it < 200 && b - a > 1e-15; ++it) {
    if (slope(x1) > slope(x2)) {
      b = x2;
      x2 = x1;
      x1 = b - r * (b - a);
    } else {
      a = x1;
      x1 = x2;
      x2 = a + r * (b - a);
    }
  }
  s_front_ = 0.5 * (a + b);
  df_front_ = slope(s_front_);  // = f'(S_front) at the tangent point
}

double BuckleyLeverett::fractional_flow(double sw) const {
  const double lw = c_.krw(sw) / c_.mu_w, lo = c_.kro(sw) / c_.mu_o;
  return lw + lo > 0 ? lw / (lw + lo) : (sw > 0.5 ? 1.0 : 0.0);
}

double BuckleyLeverett::dfractional_flow(double sw) const {
  const double h = 1e-6;
  const double a = std::max(0.0, sw - h), b = std::min(1.0, sw + h);
  return (fractional_flow(b) - fractional_flow(a)) / (b - a);
}

double BuckleyLeverett::front_position(double t) const { return c_.velocity * t / c_.porosity * df_front_; }

double BuckleyLeverett::saturation(double x, double t) const {
  if (t <= 0) return x <= 0 ? c_.s_max : c_.s_initial;
  if (x > front_position(t)) return c_.s_initial;
  // Behind the front: x = v t f'(S) / phi with S in [S_front, S_max], where f' decreases.
  const double target = x * c_.porosity / (c_.velocity * t);
  double lo = s_front_, hi = c_.s_max;
  if (dfractional_flow(hi) >= target) return c_.s_max;
  for (int it = 0; it < 200 && hi - lo > 1e-14; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (dfractional_flow(mid) > target)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace sbrm
