#pragma once
/// \file nurbs_curve.hpp
/// Rational B-spline (NURBS) curves of any degree up to kMaxDegree: evaluation by de Boor's
/// recurrence on homogeneous coordinates (Piegl & Tiller, The NURBS Book, A2.2/A4.1), first and
/// second derivatives (A2.3/A4.2), arc length by adaptive Gauss-Legendre quadrature per knot span,
/// sampling along arc length and closest-point projection.

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/vec3.hpp"

namespace sbrm {

/// Result of a closest-point projection.
struct CurveProjection {
  double u = 0;         ///< curve parameter of the closest point
  Vec3 point;           ///< the closest point [m]
  double distance = 0;  ///< its distance to the query point [m]
};

class NurbsCurve {
 public:
  static constexpr int kMaxDegree = 24;

  NurbsCurve() = default;
  /// A clamped NURBS curve. `weights` empty means all 1 (non-rational); `knots` empty means the
  /// clamped uniform knot vector on [0, 1]. Throws InvalidInput on an inconsistent definition
  /// (the model parser reports the same problems with file locations before it gets here).
  NurbsCurve(int degree, std::vector<Vec3> control_points, std::vector<double> weights = {},
             std::vector<double> knots = {});

  /// Clamped uniform knot vector on [0, 1]: degree+1 zeros, equally spaced interior knots,
  /// degree+1 ones; size num_control_points + degree + 1.
  static std::vector<double> clamped_uniform_knots(int degree, int num_control_points);

  int degree() const { return p_; }
  int num_control_points() const { return static_cast<int>(ctrl_.size()); }
  const std::vector<Vec3>& control_points() const { return ctrl_; }
  const std::vector<double>& weights() const { return w_; }
  const std::vector<double>& knots() const { return knots_; }
  bool is_rational() const { return rational_; }
  double u_min() const { return knots_[p_]; }
  double u_max() const { return knots_[knots_.size() - 1 - p_]; }
  /// Number of non-empty knot spans.
  int num_spans() const { return static_cast<int>(span_start_.size()); }

  /// Knot span index i with knots[i] <= u < knots[i+1] (the last span is closed); u is clamped.
  int find_span(double u) const;
  /// The degree+1 non-zero basis functions N[span-p .. span] at u (A2.2).
  void basis_functions(int span, double u, double* N) const;
  /// Non-zero basis functions and their derivatives up to order nder (<= 2) at u (A2.3):
  /// ders[k][j] is the k-th derivative of N[span-p+j].
  void basis_derivatives(int span, double u, int nder,
                         std::array<std::array<double, kMaxDegree + 1>, 3>& ders) const;

  /// Point on the curve at u [m].
  Vec3 point(double u) const;
  /// Point, first and second derivative with respect to u at u.
  std::array<Vec3, 3> derivatives(double u) const;
  Vec3 start() const { return ctrl_.front(); }  ///< C(u_min): exactly the first control point
  Vec3 end() const { return ctrl_.back(); }     ///< C(u_max): exactly the last control point

  /// Arc length of the whole curve [m].
  double length() const { return total_length_; }
  /// Arc length between parameters u0 <= u1 [m].
  double arc_length(double u0, double u1) const;
  /// Parameter at arc length s from the start (0 <= s <= length()).
  double param_at_length(double s) const;
  /// n >= 2 parameters equally spaced in arc length, the first u_min and the last u_max exactly.
  std::vector<double> params_by_count(int n) const;
  /// Parameters of the fewest points equally spaced in arc length with spacing <= h [m].
  std::vector<double> params_by_length(double h) const;
  /// Closest point of the curve to p (global: seeded from samples of every span, then Newton).
  CurveProjection closest_point(const Vec3& p) const;

  /// The same curve run the other way: reversed().point(a + b - u) == point(u).
  NurbsCurve reversed() const;
  /// The two pieces of the curve on [u_min, u] and [u, u_max], by knot insertion (The NURBS Book
  /// A5.1, on homogeneous coordinates): the same points at the same parameters, so a piece
  /// evaluated at t is the whole curve at t (to rounding). Requires u_min < u < u_max.
  std::pair<NurbsCurve, NurbsCurve> split(double u) const;

 private:
  double span_length(int s, double u0, double u1) const;
  double speed(double u) const;

  int p_ = 0;
  std::vector<Vec3> ctrl_;
  std::vector<double> w_;
  std::vector<double> knots_;
  std::vector<std::array<double, 4>> hw_;  ///< homogeneous control points (w x, w y, w z, w)
  bool rational_ = false;
  std::vector<int> span_start_;     ///< knot index i of each non-empty span [knots[i], knots[i+1])
  std::vector<double> cum_length_;  ///< arc length from u_min to the start of each span; +1 entry
  double total_length_ = 0;
};

/// Gauss-Legendre nodes and weights on [-1, 1] (computed by Newton's method on P_n).
struct GaussLegendre {
  std::vector<double> x, w;
  explicit GaussLegendre(int n);
};

}  // namespace sbrm
