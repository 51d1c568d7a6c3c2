#pragma once
/// \file mesh_improve.hpp
/// The mesh improvement stage after the mesher (model file: mesh.improve). Local operations that
/// keep everything the mesh must conform to exactly:
///   - every fixed point (the PLC's vertices and the well nodes) keeps its coordinates bit for bit;
///   - every constrained face (the faces on model surfaces, TetMesh::faces, and any face between
///     two regions or on the outer boundary) stays a face of the mesh, with its marker;
///   - every tet keeps its region.
/// What moves: vertices strictly inside one region (optimisation-based smoothing of the worst
/// tets' vertices), and Steiner vertices inside a facet that lies in a coordinate plane (x, y or
/// z constant: the box sides and flat surfaces), which move within that plane and keep that
/// coordinate exactly. What flips: interior faces (2-3) and interior edges (edge removal: 3-2,
/// 4-4 and n-2n-4 for rings up to 7), never a face or an edge on a constrained face. Every
/// operation is decided with exact orientation predicates (no tet turns flat or inverted) and is
/// taken only if it raises the smallest quality of the tets it touches (so the worst tet of the
/// mesh never gets worse), adds no tet above aspect ratio 6, and makes no dihedral angle below 5
/// degrees or below the smallest one it replaces (so the mesh's smallest angle never gets smaller).

#include <cstddef>
#include <string>
#include <vector>

#include "core/mesh_options.hpp"
#include "core/tet_mesh.hpp"

namespace sbrm {

struct ImproveStats {
  int passes = 0;
  size_t flips23 = 0, edge_removals = 0, smoothed = 0, facet_smoothed = 0;
  size_t fixed_points = 0, facet_points = 0, free_points = 0;  ///< classification of the points
  size_t tets_before = 0, tets_after = 0;
  double seconds = 0;
};

/// The quality every decision of the stage maximises: smallest height / longest edge of the tet
/// (the inverse of TetGen's aspect ratio, 1/1.2247 for the regular tet); <= 0 when flat or inverted.
double improve_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Improves the mesh in place. `fixed`: per point, true where the point must not move (its size
/// is the number of points, or smaller: the points beyond it are then free unless on a constrained
/// face). Points with a well marker (TetMesh::point_well) are fixed as well. Tets may be renumbered.
ImproveStats improve_mesh(TetMesh& mesh, const std::vector<char>& fixed, const ImproveOptions& options);

/// What the improvement stage must not change, checked on its result against the mesher's mesh:
/// every tet positive (exact orientation), the fixed points (the first `num_fixed` points) and the
/// well markers bit for bit, the constrained faces and their markers, each region's volume equal
/// to the mesher's within `volume_rel` relative (the mesh against the exact PLC volumes is the
/// assessment's check, apps/stages/meshers.hpp, as for any mesher's mesh). Returns one sentence per
/// broken property naming what broke and where; empty when everything held.
std::vector<std::string> improvement_kept(const TetMesh& before, const TetMesh& after, size_t num_fixed,
                                          double volume_rel = 1e-12);

}  // namespace sbrm
