#pragma once
/// \file plc_check.hpp
/// Exact self-intersection checks of a PLC: broad phase a uniform grid of the triangles' boxes on
/// every core (box_pairs.hpp; CGAL box_intersection_d where a grid does not suit), narrow phase
/// exact predicates (Epick, filtered), quick exact tests first, with shared vertices and edges handled
/// explicitly (a PLC with internal surfaces is non-manifold, so mesh-based self-intersection helpers do not
/// apply).

#include <vector>

#include "meshing/plc.hpp"

namespace sbrm {

struct PlcCheckResult {
  std::vector<PlcProblem> problems;  ///< the PLC's topology problems, then the geometric ones
  size_t pairs_tested = 0;           ///< candidate pairs from the broad phase (their boxes meet)
  size_t pairs_tested_fully = 0;     ///< of those, the pairs that the quick exact tests left to the full ones
  size_t num_problems_found = 0;     ///< before truncation of the list (max_reported)
  double points_s = 0;               ///< time of the duplicate-point search [s]
  double broad_s = 0;                ///< the degenerate facets and the triangles' boxes [s]
  double narrow_s = 0;  ///< the broad phase's pairs and their exact tests, together on every core [s]
  double near_s = 0;    ///< time of the near-contact search [s]
  bool ok() const { return problems.empty(); }
};

/// Duplicate points (distinct points within `tolerance`), degenerate (collinear) facets, and
/// triangles meeting other than in shared vertices and edges: duplicate facets, overlaps (coplanar
/// facets sharing an edge or a vertex), T-junctions (a vertex on another triangle's edge or face)
/// and intersections; and near contacts: facets closer than `tolerance` that do not meet, share no
/// vertex and belong to different surfaces or lie far apart on one (meshing/plc_geometry.hpp). Lists at most
/// 3 problems per class and pair of surfaces, and max_reported in all; a class and pair with more found than
/// listed gets a line "... N <kind> problems in all".
PlcCheckResult check_plc(const Plc& plc, double tolerance, size_t max_reported = 20);

}  // namespace sbrm
