#pragma once
/// \file well_snapping.hpp
/// Wells on a mesh that could not take them as input points (CGAL Mesh_3 takes no interior
/// points): each well node goes to the nearest mesh node, found with CGAL's kd-tree.

#include <vector>

#include "core/tet_mesh.hpp"
#include "meshing/wells.hpp"

namespace sbrm {

struct SnappedWells {
  std::vector<std::vector<Index>> nodes;  ///< per well, per well node: the nearest mesh node
  double max_distance_m = 0;              ///< the largest distance from a well node to its mesh node
};

/// Snaps every node of every well to its nearest mesh node (an exact tie between the two nearest
/// goes to the lower index) and marks those
/// nodes in mesh.point_well (a node two wells share keeps the later well).
SnappedWells snap_wells_to_nodes(TetMesh& mesh, const PlacedWells& wells);

}  // namespace sbrm
