#pragma once
/// \file mesh_options.hpp
/// The meshing options of a model file (schema: data/README.md), apart from the model itself: the
/// meshers' translation units include this light header, not core/model.hpp, so that a change to
/// the model does not recompile CGAL Mesh_3.

namespace sbrm {

enum class CurveSamplingRule { ArcLength, Parameter };

/// Options of the TetGen run (switches in meshing/tetgen_backend.cpp).
struct TetgenMeshOptions {
  bool quality = true;        ///< -q
  double radius_edge = 1.5;   ///< -q<r>: maximum radius-edge ratio (> 1)
  double min_dihedral = 10;   ///< -q<r>/<d>: minimum dihedral angle [degrees]
  double max_volume = 0;      ///< -a<V>: global maximum tet volume [m^3]; 0 = none
  bool keep_surface = false;  ///< -Y: no Steiner points on the surfaces
  int optimize_level = 2;     ///< -O<l>: TetGen's own mesh optimisation level, 0..10 (TetGen's default 2)
  int optimize_scheme = 7;    ///< -O<l>/<ops>: 1 flips, 2 vertex smoothing, 4 vertex insertion/deletion (7)
  double max_dihedral = 165;  ///< -o/<d>: the dihedral angle TetGen's optimisation works below [degrees]
  double time_limit_s = 600;  ///< stop TetGen after this long [s]
};

/// CGAL Mesh_3 criteria and optimisers (the cross-validation mesher). Sizes of 0 mean "derived
/// from the target edge length": facet and cell size = target edge length, facet distance = 1/20 of it.
struct CgalMeshOptions {
  double facet_size = 0;        ///< [m] upper bound of the surface Delaunay balls' radii
  double facet_distance = 0;    ///< [m] upper bound of the distance from facet circumcentres to the surface
  double facet_angle = 25;      ///< [degrees] lower bound of the surface triangles' angles (<= 30)
  double cell_size = 0;         ///< [m] upper bound of the tets' circumradii
  double cell_radius_edge = 3;  ///< upper bound of the tets' radius-edge ratio (>= 2 guaranteed)
  double edge_size = 0;         ///< [m] protecting balls along the features; 0 = facet size
  bool odt = false, lloyd = false, perturb = true, exude = true;  ///< optimisers (CGAL's defaults)
  double time_limit_s = 600;                                      ///< stop the CGAL run after this long [s]
  unsigned seed = 0;      ///< CGAL's random generator: the same seed repeats a run exactly
  bool parallel = false;  ///< TBB parallel meshing where built (the result then varies between runs)
};

/// The improvement stage after the mesher (meshing/mesh_improve.hpp): model file mesh.improve,
/// either true/false or a mapping of these keys.
struct ImproveOptions {
  bool enabled = true;
  int max_passes = 8;           ///< rounds of flips and smoothing; stops earlier when a round gains nothing
  double aspect_work = 3.0;     ///< tets with a larger aspect ratio (TetGen's) are worked on (> 1.2247)
  bool flips = true;            ///< face and edge flips
  bool smoothing = true;        ///< vertices inside a region move
  bool facet_smoothing = true;  ///< Steiner vertices inside coordinate-plane facets move within them
};

struct MeshOptions {
  double target_edge_length = 0;  ///< [m]; 0 = automatic (1/20 of the longest box side)
  double tolerance = 1e-3;        ///< points closer than this are the same point [m]
  /// [degrees] two surfaces meeting at a junction at a smaller wedge angle are a PLC problem
  /// (thin_wedge): no mesh there has a dihedral angle above it, and TetGen put tets in the wrong
  /// region at a 0.032-degree wedge (data/sweeps/regressions/); 0 accepts any wedge
  double min_wedge_angle = 0.1;
  CurveSamplingRule sampling = CurveSamplingRule::ArcLength;  ///< where curve samples go
  TetgenMeshOptions tetgen;
  CgalMeshOptions cgal;
  double well_spacing = 0;   ///< node spacing along wells [m]; 0 = target edge length / 2
  double well_size = 0;      ///< target edge length at the wells [m]; 0 = the well spacing
  double well_growth = 0.5;  ///< growth of the target edge length per metre away from a well [-]
  ImproveOptions improve;
};

}  // namespace sbrm
