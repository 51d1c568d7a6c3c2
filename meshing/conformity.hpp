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

/// tol: distance below which a point lies on a triangle [m].
Conformity boundary_conformity(const Plc& plc, const TetMesh& mesh, double tol);

}  // namespace sbrm
