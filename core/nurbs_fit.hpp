#pragma once
/// \file nurbs_fit.hpp
/// Fitting non-rational B-spline curves through measured points (horizon picks, well tops):
/// global interpolation (The NURBS Book A9.1, knots by averaging, eq. 9.8) and least-squares
/// approximation with a chosen degree and number of control points (section 9.4.1, knots by
/// eq. 9.69, end points interpolated).

#include <string_view>
#include <vector>

#include "core/nurbs_curve.hpp"

namespace sbrm {

enum class Parametrisation {
  Uniform,      ///< equally spaced parameters
  ChordLength,  ///< proportional to the distance between points
  Centripetal,  ///< proportional to the square root of that distance (Lee 1989; the default)
};

/// Parses "uniform", "chord_length", "centripetal"; returns false on any other text.
bool parse_parametrisation(std::string_view text, Parametrisation& out);

/// Parameters in [0, 1] of the points (first 0, last 1). Throws InvalidInput if two consecutive
/// points coincide (chord-length and centripetal parametrisations are then undefined).
std::vector<double> fit_parameters(const std::vector<Vec3>& points, Parametrisation kind);

/// The degree-p B-spline through every point (as many control points as points).
NurbsCurve interpolate_curve(const std::vector<Vec3>& points, int degree,
                             Parametrisation kind = Parametrisation::Centripetal);

/// The same through the points at the given parameters (increasing, from 0 to 1), for a
/// parametrisation the caller knows better (a crossing's parameter on a patch it lies on).
NurbsCurve interpolate_curve(const std::vector<Vec3>& points, int degree, const std::vector<double>& params);

/// The degree-p B-spline with num_control_points control points closest to the points in the
/// least-squares sense; it passes exactly through the first and the last point.
NurbsCurve approximate_curve(const std::vector<Vec3>& points, int degree, int num_control_points,
                             Parametrisation kind = Parametrisation::Centripetal);

}  // namespace sbrm
