#pragma once
/// \file cdt2.hpp
/// 2D constrained Delaunay triangulation of a planar straight-line graph with CGAL (Epick: exact
/// predicates), refined under an angle and a size criterion by
/// Delaunay_mesher_no_edge_refinement_2, so no Steiner point lands on a constraint. Every CGAL
/// type stays inside cdt2.cpp.

#include <array>
#include <optional>
#include <vector>

#include "core/vec3.hpp"

namespace sbrm {

using Point2 = std::array<double, 2>;

/// Planar straight-line graph: points, segments between them, a caller's tag per segment.
struct Pslg2 {
  std::vector<Point2> points;
  std::vector<std::array<Index, 2>> segments;
  std::vector<int> segment_tag;  ///< e.g. the curve a segment belongs to; size num_segments
};

struct CdtOptions {
  double min_angle_deg = 20.0;  ///< refinement target; at most 20.7 (Mesh_2's termination bound)
  double max_edge = 0;          ///< longest triangle edge wanted [m]; 0 = no size criterion
};

/// Triangulation of the bounded region enclosed by the constraints.
struct TriMesh2 {
  std::vector<Point2> points;                   ///< the PSLG's points (same indices), then Steiner points
  std::vector<std::array<Index, 3>> triangles;  ///< counter-clockwise
};

/// Two segments of different tags (or of one tag) that meet other than at a shared end point.
struct SegmentCrossing {
  int tag_a = -1, tag_b = -1;
  Index segment_a = kNone, segment_b = kNone;
  Point2 point{};  ///< a point of the intersection (approximate)
};

/// The first crossing of two segments of the graph (exact predicates), if any.
std::optional<SegmentCrossing> find_crossing(const Pslg2& pslg);

/// Throws InvalidInput when segments cross (call find_crossing first for a message in the
/// model's words); MeshingFailed if CGAL fails otherwise.
TriMesh2 constrained_delaunay(const Pslg2& pslg, const CdtOptions& options);

}  // namespace sbrm
