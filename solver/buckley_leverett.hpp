#pragma once
/// \file buckley_leverett.hpp
/// Analytical Buckley-Leverett solution of 1D incompressible two-phase displacement (no gravity,
/// no capillary pressure) by Welge's tangent construction, for any viscosities, initial
/// saturation and relative-permeability law.

#include <functional>

namespace sbrm {

struct BuckleyLeverettCase {
  std::function<double(double)> krw, kro;  ///< relative permeabilities of Sw
  double mu_w = 1e-3;                      ///< water viscosity [Pa s]
  double mu_o = 1e-3;                      ///< oil viscosity [Pa s]
  double s_initial = 0.0;                  ///< initial water saturation ahead of the front [-]
  double s_max = 1.0;                      ///< injected (maximal) water saturation, 1 - S_or [-]
  double velocity = 0;                     ///< Darcy (total) velocity of injection [m/s]
  double porosity = 0.2;                   ///< [-]
};

class BuckleyLeverett {
 public:
  explicit BuckleyLeverett(BuckleyLeverettCase c);

  double fractional_flow(double sw) const;   ///< f_w = (krw/mu_w) / (krw/mu_w + kro/mu_o)
  double dfractional_flow(double sw) const;  ///< d f_w / d Sw (central differences of f_w)
  /// Front saturation: the tangent point of the line from (S_initial, f(S_initial)) to f.
  double front_saturation() const { return s_front_; }
  /// Front position at time t [m]: v t f'(S_front) / phi.
  double front_position(double t) const;
  /// Water saturation at distance x [m] from the inlet at time t [s].
  double saturation(double x, double t) const;

 private:
  BuckleyLeverettCase c_;
  double s_front_ = 0, df_front_ = 0;
};

}  // namespace sbrm
