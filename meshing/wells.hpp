#pragma once
/// \file wells.hpp
/// Wells in the mesh (paper sections 5.1-5.2): each trajectory is cut where it crosses a
/// surface, the crossing points are inserted into the PLC's facets (the facet is split, so the
/// well node is a vertex of the surface and no self-intersection arises), the parts outside the
/// model are dropped, and the parts inside are sampled at the well spacing. The nodes go to
/// TetGen in the PLC's own point list (on no facet), which keeps them fixed and unmoved.
///
/// Tolerances of wells.cpp. Geometric choices (the answer changes with them, by design):
/// - mesh.tolerance (`tol`), the model's "closer than this is the same point": two crossings of a
///   trajectory closer than it are one (a trajectory through an edge or a vertex meets several
///   facets there, at points that differ by rounding; two surfaces crossed that close together
///   share the node), a piece of trajectory between two crossings shorter than it gets no nodes,
///   and a piece whose midpoint lies within it of a surface (vertically) is in no region.
/// - 0.1 of the shortest edge of the triangle a crossing is inserted into: a crossing that close to
///   a corner of the triangle, or whose place on an edge is that close to an end of the edge, is
///   that corner (no edge shorter than a tenth of the triangle's, no sliver next to a corner).
/// - barycentric coordinate 0.02: a crossing that close to an edge of its triangle (in units of the
///   triangle's height over that edge) is moved onto the edge, and every triangle on the edge is
///   split (no needle triangle along the edge).
/// Rounding guards (they keep rounded values from changing a discrete answer):
/// - 1 - 1e-12 in the number of segments of a piece: the arc length is a sum of rounded distances,
///   so a piece of exactly n well spacings would get n + 1 segments without it. Not replaceable by
///   an exact predicate: the length itself is rounded.
/// - a degenerate triangle (zero normal) is skipped when a crossing is re-located among the split
///   triangles (no division by zero), and the crossing's parameter along the segment is clamped to
///   [0, 1] (and taken as 0.5 when it is not finite), since it is computed in floating point.
/// Decided exactly (exact_predicates.hpp), with no tolerance: whether a trajectory segment meets a
/// facet (closed segment and facet; a segment in the facet's plane does not count) and, through
/// region_at, which region a point is in. (Formerly rounding guards: a relative 1e-14 for a
/// segment parallel to the facet and 1e-12 of slack in the barycentric coordinates.) The margin of
/// `tol` around a segment's bounding box only widens the set of facets that the exact test sees.

#include <optional>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "meshing/plc.hpp"

namespace sbrm {

struct WellNode {
  Index point = kNone;  ///< index in the mesh: a PLC point, or plc.points.size() + k for extra point k
  Vec3 position;
  int surface = -1;  ///< the surface it lies on (a crossing), or -1
};

struct PlacedWells {
  std::vector<Vec3> extra_points;            ///< nodes inside regions (not on a surface)
  std::vector<int> extra_point_well;         ///< well index per extra point
  std::vector<std::vector<WellNode>> nodes;  ///< per well, along the trajectory
  std::vector<std::string> names;
  size_t crossings = 0;  ///< surface crossings inserted into the PLC
};

/// A stretch of a well that runs in a surface (a horizon, a fault, a box side) instead of
/// crossing it: TetGen cannot take such a well, and its nodes there would belong to no region.
struct WellOnSurface {
  Index well = kNone;
  int surface = -1;   ///< PLC surface id (Plc::surfaces)
  Vec3 from, to;      ///< the stretch's ends
  double length = 0;  ///< [m] along the trajectory
};

/// The first well (in model order) with a stretch longer than twice the tolerance whose samples
/// (at half the well spacing) all lie within the tolerance of the PLC's surfaces, or
/// std::nullopt. Every sample is tested against every triangle whose box is near it: O(samples x
/// triangles) in the worst case, as place_wells.
std::optional<WellOnSurface> find_well_on_surface(const Model& model, const Plc& plc);

/// Places every well of the model. The PLC gains the crossing points (its triangles split there).
/// Throws InvalidInput when a well lies entirely outside the model.
PlacedWells place_wells(const Model& model, Plc& plc);

/// Target edge length [m] at each PLC point and each extra point (TetGen -m): size + growth *
/// distance to the nearest well node where that is below `far`, else 0 (no size there).
std::vector<double> well_sizing(const Plc& plc, const PlacedWells& wells, double size, double growth,
                                double far);

}  // namespace sbrm
