#pragma once
/// \file units.hpp
/// The field units of the model file in SI: the model gives permeability in mD, pressure in bar and
/// viscosity in cP; the solver computes in m^2, Pa and Pa s.

namespace sbrm {

inline constexpr double kMilliDarcy = 9.869233e-16;  ///< m^2
inline constexpr double kBar = 1e5;                  ///< Pa
inline constexpr double kCentiPoise = 1e-3;          ///< Pa s

}  // namespace sbrm
