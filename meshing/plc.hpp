#pragma once
/// \file plc.hpp
/// The piecewise linear complex (PLC) handed to the volume meshers: every surface-mesh facet as
/// triangles (a quad splits along its shorter diagonal, the fixed rule), a surface marker per
/// triangle, the region seeds, and, computed from the geometry, the region on each side of every
/// triangle and the exact volume of every region (divergence theorem).

#include <array>
#include <string>
#include <vector>

#include "core/surface_mesh.hpp"

namespace sbrm {

struct Model;

inline constexpr int kOutside = -1;   ///< outside the model's outer boundary
inline constexpr int kNoRegion = -2;  ///< a closed cell of space that no seed marks

/// The class of a PLC problem. to_string gives its spelling in report.json
/// (plc.check.problems[].kind), in the CLI's "PLC check (kind)" errors and in the batch codes.
enum class PlcProblemKind {
  // Found while building the PLC (build_plc):
  OpenEdge,       ///< open_edge: an edge of one facet only (a hole in the boundary)
  SeedOutside,    ///< seed_outside: a region seed outside the outer boundary, or above or below nothing
  SeedOnSurface,  ///< seed_on_surface: a region seed within the tolerance of a surface
  TwoSeeds,       ///< two_seeds: two region seeds in one closed cell
  NoSeed,         ///< no_seed: a closed cell without a region seed
  // Found by the check (check_plc, meshing/plc_check.hpp):
  DuplicatePoints,  ///< duplicate_points: distinct points within the tolerance
  DegenerateFacet,  ///< degenerate_facet: a facet with collinear (or repeated) corners
  DuplicateFacet,   ///< duplicate_facet: two facets with the same three corners
  Overlap,          ///< overlap: coplanar facets sharing a vertex or an edge that overlap
  TJunction,        ///< t_junction: a vertex of one facet on another facet, not its vertex
  Intersection,     ///< intersection: facets crossing each other
  NearContact,      ///< near_contact: facets of surfaces that do not meet there closer than the tolerance
  // Found from the PLC's geometry (meshing/plc_geometry.hpp; apps/stages/pipeline.cpp):
  ThinWedge,  ///< thin_wedge: two surfaces meeting at a junction at a wedge below mesh.min_wedge_angle
};

/// The kind's spelling in reports: open_edge, seed_outside, ..., intersection.
std::string to_string(PlcProblemKind kind);

/// One problem found in a PLC: its class, a message in the model's words, where, which surfaces.
struct PlcProblem {
  PlcProblemKind kind;
  std::string message;
  Vec3 where;
  std::vector<int> surfaces;
  double gap_m = -1;  ///< near_contact: the distance between the two surfaces there [m]; -1 for other kinds
};

struct Plc {
  std::vector<Vec3> points;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<int> triangle_surface;  ///< size num_triangles: surface id (SurfaceMesh::surfaces)
  std::vector<Index> triangle_facet;  ///< surface-mesh facet: quads 0..Q-1, then triangles
  std::vector<SurfaceInfo> surfaces;
  std::vector<Vec3> seeds;  ///< one per model region
  std::vector<std::string> region_names;
  /// Region on the side the triangle's normal points to ([0]) and on the other side ([1]):
  /// a region index, kOutside or kNoRegion.
  std::vector<std::array<int, 2>> triangle_regions;
  std::vector<double> region_volume;  ///< [m^3] per region
  double enclosed_volume = 0;         ///< [m^3] inside the outer boundary
  int num_cells = 0;                  ///< closed cells of space inside the outer boundary
  size_t num_open_edges = 0;
  size_t num_nonmanifold_edges = 0;  ///< edges with more than two facets (junctions)
  double max_quad_nonplanarity = 0;  ///< max over quads of d / diagonal (see plc.cpp)
  double mean_quad_nonplanarity = 0;
  std::vector<PlcProblem> problems;  ///< topology problems found while building

  /// Surfaces (names) on either side: "lower|upper".
  std::string surface_name(int s) const { return surfaces[s].name; }
};

/// Relative non-planarity of a quad: the distance d of its corners from the plane through their
/// centroid parallel to both diagonals (all four corners lie at the same distance d from it),
/// divided by the longer diagonal.
double quad_nonplanarity(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

Plc build_plc(const Model& model, const SurfaceMesh& surface);

/// The region containing point p (kOutside, kNoRegion, or a region index), from the first
/// triangle a vertical line through p meets, decided exactly (a line through an edge or a vertex
/// is perturbed symbolically, see plc.cpp); kNoRegion too when p lies within `tol` of a surface
/// along that line, or on a vertical facet.
int region_at(const Plc& plc, const Vec3& p, double tol);

}  // namespace sbrm
