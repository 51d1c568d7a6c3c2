#pragma once
/// \file conformity.hpp
/// Boundary conformity of a tet mesh to its PLC: the mesh faces carrying each surface marker
/// cover that surface exactly.

#include <string>
#include <vector>

#include "core/tet_mesh.hpp"
#include "meshing/plc.hpp"

namespace sbrm {

struct SurfaceConformity {
  std::string name;
  double plc_area = 0;   ///< area of the surface's PLC triangles [m^2]
  double mesh_area = 0;  ///< area of the mesh faces with its marker [m^2]
  size_t faces = 0;
  size_t faces_off_surface = 0;  ///< mesh faces whose centroid lies on no PLC triangle of the surface
  size_t facets_uncovered = 0;   ///< PLC triangles whose centroid lies in no mesh face of the surface
};

struct Conformity {
  std::vector<SurfaceConformity> surfaces;
  double max_area_rel_error = 0;
  bool ok(double rel_tol = 1e-9) const;
};

/// How close a mesh must follow its PLC to conform. A mesher that keeps the surfaces (TetGen:
/// facet_distance 0) must put its faces on them up to rounding: 1e-6 of the box diagonal, areas
/// to 1e-9. One that approximates them (CGAL Mesh_3) within its facet-distance criterion, areas to
/// 0.5%.
struct ConformityTolerance {
  double distance_m = 0;  ///< a point within this of a triangle lies on it [m]
  double area_rel = 0;    ///< largest relative difference of a surface's mesh and PLC areas
};
ConformityTolerance conformity_tolerance(double facet_distance, double box_diagonal);

/// tol: distance below which a point lies on a triangle [m].
Conformity boundary_conformity(const Plc& plc, const TetMesh& mesh, double tol);

/// Region volumes of a mesh whose mesher keeps the PLC (TetGen) agree with the exact PLC volumes
/// to about 1e-14; beyond this (relative) tets carry the wrong region: the mesher failed silently.
inline constexpr double kRegionVolumeTolerance = 1e-9;

/// Whether a mesh reproduces its PLC: every region's volume against the exact PLC volume, and the
/// conformity. The verdict "the mesher missed the model" that sbrm mesh announces and sbrm batch
/// counts as a mesher error, computed in this one place.
struct MeshExactness {
  double worst_volume_rel_error = 0;  ///< max over regions of |V_mesh - V_exact| / V_exact
  int worst_region = -1;
  bool conformity_ok = true;
  bool volumes_ok() const { return worst_volume_rel_error <= kRegionVolumeTolerance; }
  bool ok() const { return volumes_ok() && conformity_ok; }
  /// "" when ok, else "region_volumes" (checked first) or "conformity".
  const char* failure_code() const {
    return !volumes_ok() ? "region_volumes" : !conformity_ok ? "conformity" : "";
  }
};

/// mesh_volume: per region, the mesh's volume [m^3]; exact: the PLC's (Plc::region_volume).
MeshExactness mesh_exactness(const std::vector<double>& mesh_volume, const std::vector<double>& exact,
                             const Conformity& conformity, const ConformityTolerance& tol);

}  // namespace sbrm
