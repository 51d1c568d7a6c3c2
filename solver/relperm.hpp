#pragma once
/// \file relperm.hpp
/// Relative permeability laws. Pure functions with their derivatives beside them.

namespace sbrm {

/// Brooks-Corey (1964) with pore-size index lambda and irreducible water saturation S_iw, no
/// residual oil. Effective saturation Se = (Sw - S_iw) / (1 - S_iw), clamped to [0, 1]:
///   krw = Se^((2 + 3 lambda) / lambda),  kro = (1 - Se)^2 (1 - Se^((2 + lambda) / lambda)).
/// lambda = 2 gives the paper's eqs. (8)-(9): krw = Se^4, kro = (1 - Se)^2 (1 - Se^2).
struct BrooksCorey {
  double swi = 0.0;     ///< irreducible water saturation [-]
  double lambda = 2.0;  ///< pore-size distribution index [-]

  double effective(double sw) const;  ///< Se in [0, 1]
  double krw(double sw) const;
  double kro(double sw) const;
  double dkrw(double sw) const;  ///< d krw / d Sw (0 outside (S_iw, 1))
  double dkro(double sw) const;  ///< d kro / d Sw (0 outside (S_iw, 1))
};

}  // namespace sbrm
