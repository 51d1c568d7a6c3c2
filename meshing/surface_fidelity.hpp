#pragma once
/// \file surface_fidelity.hpp
/// How closely the mesh faces carrying a surface's marker follow that surface of the PLC:
/// one-sided and symmetric Hausdorff distances, estimated on dense samples of both sides
/// (every triangle sampled on a barycentric grid finer than `spacing`), with CGAL AABB trees.

#include <string>
#include <vector>

#include "core/tet_mesh.hpp"
#include "meshing/plc.hpp"

namespace sbrm {

struct SurfaceFidelity {
  std::string name;
  size_t mesh_faces = 0;
  double mesh_to_surface = 0;  ///< max over the mesh faces' samples of the distance to the surface [m]
  double surface_to_mesh = 0;  ///< max over the surface's samples of the distance to the mesh faces [m]
  double symmetric = 0;        ///< the larger of the two [m]
  size_t samples = 0;          ///< points sampled on both sides
  Vec3 where;                  ///< the sample where the symmetric distance is reached [m]
};

/// spacing 0: chosen so that about a million points are sampled in all.
std::vector<SurfaceFidelity> surface_fidelity(const Plc& plc, const TetMesh& mesh, double spacing = 0);

}  // namespace sbrm
