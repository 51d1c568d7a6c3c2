#pragma once
/// \file dual_mesh.hpp
/// Edge-based median-dual control volumes of a P1 tet mesh (paper section 4, appendix B): elements
/// and nodes surrounding nodes (CSR), the unique edges, per edge the vector area of the dual faces
/// shared by its two control volumes (the "umbrella" of figure 3c, oriented from the first node to
/// the second), per node the control-volume volume, and per boundary node the outward boundary
/// area vector per surface marker. Built in time and memory linear in the number of tets.

#include <array>
#include <span>
#include <vector>

#include "core/tet_mesh.hpp"

namespace sbrm {

/// Compressed rows: row r is cols[offsets[r] .. offsets[r+1]).
struct Csr {
  std::vector<Index> offsets;  ///< size num_rows + 1, offsets[0] == 0
  std::vector<Index> cols;
  std::span<const Index> row(Index r) const {
    return {cols.data() + offsets[r], static_cast<size_t>(offsets[r + 1] - offsets[r])};
  }
  Index num_rows() const { return static_cast<Index>(offsets.size()) - 1; }
};

/// Outward boundary area of one node's control volume on one surface.
struct BoundaryArea {
  Index node = kNone;
  SurfaceId surface =
      kNoSurface;  ///< the mesh's surface of the boundary faces, kNoSurface if they carry none
  Vec3 area;       ///< [m^2], outward
};

struct DualMesh {
  Csr node_tets;                            ///< tets around each node
  Csr node_nodes;                           ///< nodes around each node (sorted, without the node itself)
  std::vector<std::array<Index, 2>> edges;  ///< unique edges, first < second
  std::vector<Vec3> edge_area;  ///< dual-face vector area per edge, oriented first -> second [m^2]
  std::vector<std::array<Index, 6>> tet_edges;  ///< per tet: its edges 01, 02, 03, 12, 13, 23
  std::vector<double> cv_volume;                ///< per node [m^3]
  std::vector<BoundaryArea> boundary;           ///< per (node, surface) on the mesh's outer boundary
};

DualMesh build_dual_mesh(const TetMesh& mesh);

/// Gradients of the four P1 shape functions of a tet (constant), and its volume.
std::array<Vec3, 4> p1_gradients(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                                 double* volume = nullptr);

/// The median-dual face pieces of one tet: for each of its six edges (01, 02, 03, 12, 13, 23), the
/// vector area of the dual face inside the tet, oriented from the edge's first to second node.
std::array<Vec3, 6> tet_dual_faces(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

inline constexpr int kTetEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

}  // namespace sbrm
