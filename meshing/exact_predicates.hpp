#pragma once
/// \file exact_predicates.hpp
/// Exact geometric predicates on Vec3 for the meshing code that decides topology (plc.cpp,
/// wells.cpp): CGAL's filtered exact predicates (Epick) and exact rational arithmetic behind a
/// plain interface, so that those files need not compile CGAL's kernel themselves. Every answer is
/// the one for the exact values of the given doubles: no tolerance, no rounding.

#include <array>
#include <vector>

#include "core/vec3.hpp"

namespace sbrm::exact {

/// The sign (-1, 0, 1) of det[q - p, r - p, s - p]: 1 when s lies on the side of the plane through
/// p, q, r that the normal (q - p) x (r - p) points to, 0 when the four are coplanar.
int orientation(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s);

/// For s in the plane of p, q, r (not collinear): 1 when s lies on the same side of the line pq as
/// r, 0 on the line, -1 on the other side.
int coplanar_orientation(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s);

bool collinear(const Vec3& p, const Vec3& q, const Vec3& r);

/// The sign of det[q - p, r - p] of the points projected to the x-y plane: 1 for a left turn.
int orientation_xy(const Vec3& p, const Vec3& q, const Vec3& r);

/// Does s lie on the closed triangle (p, q, r) (not degenerate)?
bool triangle_has_on(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s);

/// Does the closed segment [a, b] meet the closed triangle (p, q, r) (not degenerate)?
bool segment_meets_triangle(const Vec3& a, const Vec3& b, const Vec3& p, const Vec3& q, const Vec3& r);

/// The half-planes bounded by the line through pa and pb that contain the points corners[i], in
/// counter-clockwise order about the axis pb - pa (right-handed), decided exactly: the indices of
/// `corners` in that order. The order starts at the first corner not on the line (the reference):
/// a half-plane is in the first half-turn [0, pi) when its corner lies on the positive side of the
/// reference's plane (pa, pb, c_ref), or on the reference's half-plane itself; within a half-turn,
/// c_u comes before c_w when orientation(pa, pb, c_u, c_w) > 0. Corners on the line (degenerate
/// facets) have no angle and come first; ties (half-planes at one angle) keep their index order.
std::vector<size_t> order_around_edge(const Vec3& pa, const Vec3& pb, const std::vector<Vec3>& corners);

using Triangle = std::array<Vec3, 3>;

/// For a triangle that is not vertical (orientation_xy != 0): h, the height above s (negative:
/// below) of the point where the vertical line through s meets the triangle's plane.
/// compare_vertical_distance compares |h| of t1 and t2 (-1: t1's is smaller, 0: equal, 1: larger).
/// With (dx, dy) = (0, 0) the line is the one through s. With dx, dy in {-1, 1} it is the line
/// through s + (dx e, dy e^2) for an infinitesimal e > 0 (a symbolic perturbation: the one that
/// orientation_xy ties are broken by in plc.cpp's vertical ray), which breaks ties of |h| by the
/// slopes of the planes: equal |h| there means planes through one point of that line with the
/// same gradient.
int compare_vertical_distance(const Vec3& s, const Triangle& t1, const Triangle& t2, int dx, int dy);

/// |h| from its exact value, within a unit in the last place.
double vertical_distance(const Vec3& s, const Triangle& t);

}  // namespace sbrm::exact
