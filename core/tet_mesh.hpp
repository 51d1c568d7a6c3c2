#pragma once
/// \file tet_mesh.hpp
/// The tetrahedral mesh every mesher produces and every later stage consumes.

#include <array>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace sbrm {

/// Region and surface indices: into TetMesh::region_names and surface_names (the PLC's and the
/// model's order). Negative values are the named sentinels below (and meshing/plc.hpp's kOutside,
/// kNoRegion for the space around and between the PLC's cells).
using RegionId = int;
using SurfaceId = int;
inline constexpr SurfaceId kNoSurface = -1;  ///< a face, node or boundary piece on no model surface

struct TetMesh {
  std::vector<Vec3> points;                 ///< size num_points [m]
  std::vector<std::array<Index, 4>> tets;   ///< positive orientation (volume > 0)
  std::vector<RegionId> tet_region;         ///< size num_tets: region index into region_names
  std::vector<std::array<Index, 3>> faces;  ///< faces on model surfaces (boundary and internal)
  std::vector<SurfaceId> face_surface;      ///< size num_faces: surface index into surface_names
  std::vector<int> point_well;              ///< size num_points: well index, kNone where none
  std::vector<std::string> region_names, surface_names, well_names;
};

/// Signed volume det[b-a, c-a, d-a] / 6 of the tet (a, b, c, d) [m^3]: positive when d lies on
/// the side the right-hand normal of (a, b, c) points to.
double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Throws sbrm::Error naming the first violated invariant: array sizes, index ranges,
/// positive tet volumes, region and surface indices in range.
void check_invariants(const TetMesh& mesh);

}  // namespace sbrm
