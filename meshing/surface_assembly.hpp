#pragma once
/// \file surface_assembly.hpp
/// The watertight hybrid surface mesh (paper section 3, steps 3-7): structured quad grids on the
/// Coons patches on the shared curve samples, the vertical corner lines split at every curve end,
/// and the four vertical box sides triangulated by constrained Delaunay on the curves lying on them.

#include "core/model.hpp"
#include "core/surface_mesh.hpp"
#include "meshing/curve_sampling.hpp"

namespace sbrm {

struct SurfaceOptions {
  double side_min_angle_deg = 20.0;  ///< CDT refinement angle on the sides (<= 20.7)
  double side_max_edge = 0;          ///< longest side-triangle edge [m]; 0 = the target edge length
};

/// Box side numbering: 0 x = min, 1 x = max, 2 y = min, 3 y = max.
const char* side_name(int side);

/// Throws InvalidInput naming the curves when two curves cross on a side.
SurfaceMesh build_surface_mesh(const Model& model, const CurveSampling& sampling,
                               const SurfaceOptions& options = {});

}  // namespace sbrm
