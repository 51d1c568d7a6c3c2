#include "solver/relperm.hpp"

#include <algorithm>
#include <cmath>

namespace sbrm {

double BrooksCorey::effective(double sw) const { return std::clamp((sw - swi) / (1 - swi), 0.0, 1.0); }

double BrooksCorey::krw(double sw) const { return std::pow(effective(sw), (2 + 3 * lambda) / lambda); }

double BrooksCorey::kro(double sw) const {
  const double se = effective(sw);
  return (1 - se) * (1 - se) * (1 - std::pow(se, (2 + lambda) / lambda));
}

double BrooksCorey::dkrw(double sw) const {
  const double se = (sw - swi) / (1 - swi);
  if (se <= 0 || se >= 1) return 0;
  const double e = (2 + 3 * lambda) / lambda;
  return e * std::pow(se, e - 1) / (1 - swi);
}

double BrooksCorey::dkro(double sw) const {
  const double se = (sw - swi) / (1 - swi);
  if (se <= 0 || se >= 1) return 0;
  const double e = (2 + lambda) / lambda;
  const double d = -2 * (1 - se) * (1 - std::pow(se, e)) - (1 - se) * (1 - se) * e * std::pow(se, e - 1);
  return d / (1 - swi);
}

}  // namespace sbrm
