#pragma once
// The unit cube as 12 outward triangles on one surface: the base PLC of several meshing tests.

#include <string>

#include "meshing/plc.hpp"

namespace sbrm::test {

inline Plc unit_cube_plc(const std::string& surface_name) {
  Plc p;
  p.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  p.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  p.surfaces = {{surface_name, SurfaceKind::Side, 0}};
  p.triangle_surface.assign(12, 0);
  for (Index t = 0; t < 12; ++t) p.triangle_facet.push_back(t);
  return p;
}

}  // namespace sbrm::test
