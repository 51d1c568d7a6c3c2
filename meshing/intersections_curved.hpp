#pragma once
/// \file intersections_curved.hpp
/// The crossing of two patches of which at least one is curved (meshing/intersections.hpp cuts the
/// model along it). Internal to meshing/.
///
/// Each patch is sampled as a triangle soup on a uniform parameter grid (cells of about a quarter
/// of the model's edge length, 8 to 96 along each direction) and the two soups are intersected
/// exactly (CGAL's Epeck, every candidate pair from box_intersection_d): exact points, so the
/// segments chain into polylines by exact equality, and coplanar overlaps and branch points are
/// recognised, never guessed. The chained polyline fixes the topology and the starting points; the
/// curve itself is then found on the smooth surfaces: every point by Newton's method on
/// A(u, v) = B(s, t) with the point held in the plane across the curve, and each end where the
/// two patches' edge curves meet (Gauss-Newton on the two curve parameters). Triangles touching a
/// curve or a corner the two patches share are left out: a shared curve is not a crossing.

#include <array>
#include <vector>

#include "core/model.hpp"

namespace sbrm::detail {

/// A crossing of two patches from one edge of both to another edge of both.
struct SurfaceCrossing {
  Index a = kNone, b = kNone;
  /// Points on both smooth surfaces, from end to end: a sixteenth of the edge length apart, or
  /// closer where the curve needs them to stay within a hundredth of mesh.tolerance of both.
  std::vector<Vec3> points;
  std::vector<std::array<double, 2>> uv_a, uv_b;  ///< the points' parameters on a and on b
  /// The derived curve's parameter at each point, in [0, 1]: the coordinate across which the
  /// patch with the smaller name is cut (its v for a cut from its v=0 edge to its v=1 edge), so a
  /// curve sampled uniformly in its parameter is sampled as that patch's opposite edge is, and the
  /// cells between them are not sheared; the centripetal parameters where that coordinate does not
  /// increase along the curve.
  std::vector<double> t;
  NurbsCurve curve;      ///< the derived curve: the cubic B-spline through the points at t
  double fit_error = 0;  ///< its largest distance to the two surfaces between the points [m]
  std::array<int, 2> edge_a{-1, -1}, edge_b{-1, -1};  ///< PatchEdge of a and of b at each end
  std::array<double, 2> param_a{}, param_b{};         ///< the parameters of those edges' curves there
  double max_gap = 0;                                 ///< largest |A(uv_a) - B(uv_b)| over the points [m]
};

/// The crossings of patches a and b, each from its end with the smaller (x, y, z) to the other,
/// the same bit for bit whichever of the two comes first in the model. Appends a located message to
/// `problems` for what cannot be cut yet or is no crossing a model can have: a closed loop, a branch, an end
/// inside a patch, a crossing through a corner, overlapping (coplanar) surfaces, a point Newton's method
/// cannot put on both surfaces (tangent surfaces).
std::vector<SurfaceCrossing> curved_crossings(const Model& m, Index a, Index b,
                                              std::vector<Diagnostic>& problems);

/// The box of the patch's sampled surface (not of its curves' control points: a Coons patch may
/// leave their hull), grown by `grow`.
BBox3 sampled_box(const Model& m, Index patch, double grow);

/// Which side of the patch's surface p lies on: +1 along the normal f_u x f_v at the closest
/// point, -1 against it, 0 within `tolerance` of the surface.
int side_of_surface(const CoonsPatch& s, const Vec3& p, double tolerance);

}  // namespace sbrm::detail
