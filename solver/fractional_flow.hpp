#pragma once
/// \file fractional_flow.hpp
/// Phase mobilities, the fractional flow of water f_w = lambda_w / (lambda_w + lambda_o), and a
/// table of bounds on the slope of f_w over saturation intervals: the Lipschitz constant that
/// limits the explicit saturation step of IMPES (impes.hpp).

#include <vector>

#include "solver/relperm.hpp"

namespace sbrm {

/// Mobilities kr / mu [1/(Pa s)] of water and oil, and f_w; f_w = 1 where both are 0.
struct Mobility {
  BrooksCorey relperm;
  double mu_w = 1e-3, mu_o = 1e-3;  ///< viscosities [Pa s]

  double water(double s) const { return relperm.krw(s) / mu_w; }
  double oil(double s) const { return relperm.kro(s) / mu_o; }
  double total(double s) const { return water(s) + oil(s); }
  double fw(double s) const {
    const double w = water(s), t = w + oil(s);
    return t > 0 ? w / t : 1.0;
  }
};

/// The secant slopes of f_w on `bins` equal cells of [S_iw, 1], raised by 2%, with their range
/// maxima in O(1) (a sparse table: level l holds the maxima of 2^l consecutive cells).
class FractionalFlowTable {
 public:
  explicit FractionalFlowTable(const Mobility& mobility, int bins = 1000);
  /// A bound on |f_w(x) - f_w(y)| / |x - y| for x, y in [a, b], a <= b: the largest cell slope
  /// from one cell below a's to one cell above b's (a secant inside a cell can exceed that
  /// cell's own secant slope).
  double max_slope(double a, double b) const;

 private:
  int bins_;
  double s_lo_, width_;
  std::vector<std::vector<double>> table_;  ///< table_[l][k] = max of the slopes k .. k + 2^l - 1
};

}  // namespace sbrm
