#pragma once
/// \file curved_surface.hpp
/// Unstructured triangular meshing of one curved Coons patch (paper appendix A): constrained
/// Delaunay in 2D coordinates of the patch, mapped to 3D through the structured triangulation of
/// an M x N grid (eqs. A.2-A.3). The 2D coordinates are either the parametric (u, v) or the
/// distance coordinates of eq. (A.1), which keep the patch's dimensions and aspect ratio.

#include <array>
#include <vector>

#include "core/coons_patch.hpp"
#include "meshing/cdt2.hpp"

namespace sbrm {

enum class SurfaceCoordinates { Parametric, Distance };

struct CurvedSurfaceOptions {
  int grid_u = 61, grid_v = 21;  ///< structured grid M x N (the paper's figure A.14: 61 x 21)
  double min_angle_deg = 20.0;   ///< CDT refinement angle in 2D (<= 20.7)
};

struct CurvedSurfaceMesh {
  std::vector<Point2> coords;  ///< 2D coordinates of each point (u,v) or (du,dv)
  std::vector<Vec3> points;    ///< the points mapped to 3D [m]
  std::vector<std::array<Index, 3>> triangles;
};

/// Distance coordinates (eq. A.1) of the nodes of a structured grid, index i + nu * j.
std::vector<Point2> distance_coordinates(const StructuredGrid& g);

/// Meshes the patch in the chosen 2D coordinates: the boundary is the grid's boundary nodes, the
/// size bound the longest boundary segment in those coordinates.
CurvedSurfaceMesh mesh_curved_patch(const CoonsPatch& patch, SurfaceCoordinates coords,
                                    const CurvedSurfaceOptions& options = {});

/// Triangle aspect ratio as in appendix A: circumradius / (2 inradius) = abc / (8 (s-a)(s-b)(s-c));
/// 1 for an equilateral triangle, infinite for a degenerate one.
double triangle_aspect_ratio(const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace sbrm
