#pragma once
/// \file plc_writers.hpp
/// Writers of the surface mesh and the PLC: OUT/surface.vtu (hybrid quads and triangles, cell
/// fields surface_id, region_front, region_back, non_planarity) and TetGen's .poly format.

#include <filesystem>

#include "core/surface_mesh.hpp"
#include "meshing/plc.hpp"

namespace sbrm {

/// surface.vtu: the surface mesh as quads and triangles. region_front is the region on the side
/// the facet's normal points to (right-hand rule on the corner order), region_back the other;
/// -1 outside, -2 a cell no seed marks.
void write_surface_vtu(const std::filesystem::path& path, const SurfaceMesh& sm, const Plc& plc);

/// TetGen .poly (0-based): every PLC triangle as a facet with marker = surface id + 1, no holes,
/// one region per seed with attribute = region index + 1 and no volume bound (-1).
void write_poly(const std::filesystem::path& path, const Plc& plc);

}  // namespace sbrm
