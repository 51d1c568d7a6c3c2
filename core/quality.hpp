#pragma once
/// \file quality.hpp
/// Tetrahedron quality measures, as TetGen defines them, and their summary over a mesh.

#include <array>
#include <vector>

#include "core/histogram.hpp"
#include "core/tet_mesh.hpp"

namespace sbrm {

struct TetQuality {
  double volume = 0;                     ///< [m^3]
  double aspect_ratio = 0;               ///< longest edge / smallest height (TetGen's; equilateral 1.2247)
  double radius_edge = 0;                ///< circumradius / shortest edge (equilateral 0.6124)
  std::array<double, 6> dihedral_deg{};  ///< at edges 01, 02, 03, 12, 13, 23 [degrees]
  double min_dihedral_deg() const;
  double max_dihedral_deg() const;
};

TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

struct RegionVolume {
  int id = 0;
  std::string name;
  size_t tets = 0;
  double volume = 0;  ///< sum of its tets' volumes [m^3]
};

struct MeshQuality {
  std::vector<TetQuality> tets;
  double aspect_max = 0, aspect_mean = 0;
  double fraction_aspect_above_6 = 0;
  double dihedral_min = 180, dihedral_max = 0;
  double radius_edge_max = 0;
  double volume_min = 0, volume_total = 0;
  Histogram aspect_hist, dihedral_hist, radius_edge_hist;
  std::vector<RegionVolume> regions;
};

MeshQuality measure_quality(const TetMesh& mesh);

}  // namespace sbrm
