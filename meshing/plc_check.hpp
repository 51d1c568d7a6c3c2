#pragma once
/// \file plc_check.hpp
/// Exact self-intersection checks of a PLC: broad phase CGAL box_intersection_d, narrow phase
/// exact predicates (Epick), with shared vertices and edges handled explicitly (a PLC with
/// internal surfaces is non-manifold, so mesh-based self-intersection helpers do not apply).

#include <vector>

#include "meshing/plc.hpp"

namespace sbrm {

struct PlcCheckResult {
  std::vector<PlcProblem> problems;                ///< the PLC's topology problems, then the geometric ones
  size_t pairs_tested = 0;                         ///< candidate pairs from the broad phase
  size_t num_problems_found = 0;                   ///< before truncation of the list (max_reported)
  double points_s = 0, broad_s = 0, narrow_s = 0;  ///< time of the phases [s]
  double near_s = 0;                               ///< time of the near-contact search [s]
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
