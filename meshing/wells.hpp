#pragma once
/// \file wells.hpp
/// Wells in the mesh (paper sections 5.1-5.2): each trajectory is cut where it crosses a
/// surface, the crossing points are inserted into the PLC's facets (the facet is split, so the
/// well node is a vertex of the surface and no self-intersection arises), the parts outside the
/// model are dropped, and the parts inside are sampled at the well spacing. The nodes go to
/// TetGen in the PLC's own point list (on no facet), which keeps them fixed and unmoved.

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

/// Places every well of the model. The PLC gains the crossing points (its triangles split there).
/// Throws InvalidInput when a well lies entirely outside the model.
PlacedWells place_wells(const Model& model, Plc& plc);

/// Target edge length [m] at each PLC point and each extra point (TetGen -m): size + growth *
/// distance to the nearest well node where that is below `far`, else 0 (no size there).
std::vector<double> well_sizing(const Plc& plc, const PlacedWells& wells, double size, double growth,
                                double far);

}  // namespace sbrm
