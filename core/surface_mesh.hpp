#pragma once
/// \file surface_mesh.hpp
/// The hybrid surface mesh of a model: quads from the Coons patch grids, triangles from the
/// vertical box sides, one surface id per facet. Points are shared (indices), never duplicated.

#include <array>
#include <string>
#include <vector>

#include "core/coons_patch.hpp"
#include "core/vec3.hpp"

namespace sbrm {

enum class SurfaceKind { Patch, Side };

struct SurfaceInfo {
  std::string name;  ///< patch name, or side_xmin / side_xmax / side_ymin / side_ymax
  SurfaceKind kind = SurfaceKind::Patch;
  Index source = kNone;  ///< patch index in the model, or side number 0..3
};

struct SurfaceMesh {
  std::vector<Vec3> points;                      ///< size num_points [m]
  std::vector<std::array<Index, 4>> quads;       ///< patch cells (i,j),(i+1,j),(i+1,j+1),(i,j+1)
  std::vector<int> quad_surface;                 ///< size num_quads: surface id
  std::vector<std::array<Index, 3>> tris;        ///< side triangles
  std::vector<int> tri_surface;                  ///< size num_tris: surface id
  std::vector<SurfaceInfo> surfaces;             ///< patches first (surface id = patch index), then the sides
  std::vector<std::vector<Index>> curve_points;  ///< per model curve: the point ids of its samples
  std::vector<StructuredGrid> patch_grids;       ///< per patch: its structured grid (sbrm build writes them)
  size_t num_steiner_side_points = 0;            ///< points the side triangulations added inside the sides
};

}  // namespace sbrm
