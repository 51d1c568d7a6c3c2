#pragma once
/// \file fractional_flow.hpp
/// Phase mobilities, the fractional flow of water f_w = lambda_w / (lambda_w + lambda_o), and a
/// table of bounds on the slope of f_w over saturation intervals: the Lipschitz constant that
/// limits the explicit saturation step of IMPES (impes.hpp).

#include <functional>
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
  /// d f_w / d S_w (0 where both mobilities vanish).
  double dfw(double s) const {
    const double w = water(s), o = oil(s), t = w + o;
    if (!(t > 0)) return 0.0;
    const double dw = relperm.dkrw(s) / mu_w, dor = relperm.dkro(s) / mu_o;
    return (dw * o - w * dor) / (t * t);
  }
};

/// f_w as the transport sees it: any non-decreasing function on [s_lo, 1] (Mobility::fw for
/// Brooks-Corey; a linear one for the advection tests).
struct FractionalFlow {
  std::function<double(double)> fw;
  double s_lo = 0;  ///< the saturation below which nothing flows: S_iw
  static FractionalFlow of(const Mobility& m) {
    return {[m](double s) { return m.fw(s); }, m.relperm.swi};
  }
};

/// f_w tabulated: exact at 2^14 + 1 equally spaced saturations of [S_iw, 1], linear in between
/// (so monotone where f_w is, and within 1e-7 of it for the Brooks-Corey curves), constant
/// outside. The transport evaluates f_w several times per edge and step; std::pow would
/// dominate its time.
class FractionalFlowCurve {
 public:
  explicit FractionalFlowCurve(const FractionalFlow& flow, int bins = 1 << 14);
  double operator()(double s) const {
    double x = (s - s_lo_) * inv_width_;
    if (!(x > 0)) return f_.front();
    if (x >= bins_) return f_.back();
    const int k = static_cast<int>(x);
    return f_[k] + (x - k) * (f_[k + 1] - f_[k]);
  }
  /// The slope of the piece s lies on (0 outside [S_iw, 1]).
  double slope(double s) const {
    const double x = (s - s_lo_) * inv_width_;
    if (!(x >= 0) || x >= bins_) return 0.0;
    const int k = static_cast<int>(x);
    return (f_[k + 1] - f_[k]) * inv_width_;
  }

 private:
  int bins_;
  double s_lo_, inv_width_;
  std::vector<double> f_;
};

/// The secant slopes of f_w on `bins` equal cells of [S_iw, 1], raised by 2%, with their range
/// maxima in O(1) (a sparse table: level l holds the maxima of 2^l consecutive cells).
class FractionalFlowTable {
 public:
  explicit FractionalFlowTable(const Mobility& mobility, int bins = 1000)
      : FractionalFlowTable(FractionalFlow::of(mobility), bins) {}
  explicit FractionalFlowTable(const FractionalFlow& flow, int bins = 1000);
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
