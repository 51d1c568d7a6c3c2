#pragma once
/// \file plc_geometry.hpp
/// The geometric bound of a PLC, before meshing (issue #13, item 1): the smallest wedge angle at
/// every junction, and the closest approach between facets that do not meet.
///
/// A junction is a PLC edge shared by three or more facets, or by facets of two different surfaces
/// (a surface meeting a box side or another surface). Around such an edge the facets are ordered
/// exactly (exact::order_around_edge); between two cyclically consecutive facets lies a wedge of one
/// region, whose angle (in double) is the dihedral angle between them. Every conforming tet mesh has
/// tets around that edge whose dihedral angles there sum to the wedge's angle, so one of them has a
/// dihedral angle at most that small: the smallest wedge is an upper bound of the smallest dihedral
/// angle any conforming mesh of the PLC can reach. Wedges outside the model are not counted.
///
/// The closest approach is the smallest distance between two facets that share no vertex and either
/// belong to different surfaces or, on one surface, are far apart on it (no vertex of one is a vertex
/// or an edge neighbour of a vertex of the other). Candidate pairs come from CGAL's
/// box_intersection_d on boxes grown by the distance searched; distances are computed in double and
/// decided exactly (rational arithmetic) where they decide a near contact against the tolerance.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "meshing/plc.hpp"

namespace sbrm {

/// The smallest wedge at one junction curve (a model curve, or a vertical box edge).
struct JunctionWedge {
  std::string curve;        ///< the model curve the edges lie on, or "box edge x=.. y=.." / "edge" (none)
  int curve_id = -1;        ///< index of the model curve, -1 if none
  double angle_deg = 0;     ///< the smallest wedge angle along this junction [degrees]
  int surface_a = -1;       ///< the surfaces of the two facets bounding that wedge
  int surface_b = -1;       ///<   (a: first counter-clockwise about the edge, b: the next)
  int region = -1;          ///< the region inside the wedge
  Vec3 where;               ///< the midpoint of that edge
  Vec3 edge_from, edge_to;  ///< that edge's ends
  size_t edges = 0;         ///< junction edges on this curve
};

/// Two facets that come close without meeting.
struct FacetGap {
  Index tri_a = kNone, tri_b = kNone;
  int surface_a = -1, surface_b = -1;  ///< surface_a <= surface_b
  double gap_m = 0;                    ///< their distance [m]
  Vec3 on_a, on_b;                     ///< the closest points on each
  Vec3 where() const { return 0.5 * (on_a + on_b); }
};

struct PlcGeometry {
  size_t junction_edges = 0;
  /// Per junction curve its smallest wedge, smallest first (the first is the PLC's bound).
  std::vector<JunctionWedge> junctions;
  bool has_closest = false;
  FacetGap closest;  ///< the closest approach between facets that do not meet (when has_closest)
  double seconds = 0;
  /// The bound: the smallest wedge angle over all junctions (180 when there is no junction).
  double bound_deg() const { return junctions.empty() ? 180.0 : junctions.front().angle_deg; }
};

/// The PLC's junction wedges and closest approach. `curve_points` (SurfaceMesh::curve_points) and
/// `curve_names` (one per model curve) name the curve each junction edge lies on.
PlcGeometry measure_plc_geometry(const Plc& plc, const std::vector<std::vector<Index>>& curve_points,
                                 const std::vector<std::string>& curve_names);

/// Pairs of facets closer than `tolerance` (decided exactly) that share no vertex, belong to
/// different surfaces or lie far apart on one (as for the closest approach), and do not meet
/// (exactly: those that do are the check's intersections and T-junctions). Sorted by gap.
std::vector<FacetGap> near_contacts(const Plc& plc, double tolerance);

/// near_contacts() on pairs from a broad phase of the caller's (check_plc's, which finds the pairs
/// of its intersection tests and these in one pass): grow every triangle's box by grow(), offer each
/// pair of boxes that meet to candidate() (from any thread), and decide() the candidates.
class NearContactSearch {
 public:
  NearContactSearch(const Plc& plc, double tolerance);
  ~NearContactSearch();
  NearContactSearch(const NearContactSearch&) = delete;
  NearContactSearch& operator=(const NearContactSearch&) = delete;
  double grow() const;  ///< half the search distance (0 with no tolerance: nothing to find)
  /// The pair's gap when they may be a near contact (apart as above, within the search distance).
  std::optional<FacetGap> candidate(Index tri_a, Index tri_b) const;
  /// The candidates that are near contacts, decided exactly; sorted as near_contacts() sorts.
  std::vector<FacetGap> decide(std::vector<FacetGap> candidates) const;

 private:
  friend std::vector<FacetGap> near_contacts(const Plc& plc, double tolerance);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sbrm
