#pragma once
/// \file cvfem.hpp
/// Control-volume finite-element pressure (Forsyth 1990): pressure on nodes, piecewise linear in
/// tets. Per edge ij the coefficient A_ij of the flux out of control volume i is assembled from
/// the P1 gradients and the dual-face vector areas, A_ij = -sum_T sum_k (K_T grad N_j) . S_ik^T,
/// which equals the P1 Galerkin stiffness entry; the flux i -> j is lambda_ij T_ij (p_i - p_j)
/// with T_ij = -A_ij and the total mobility lambda_ij upwinded per edge. T_ij < 0 is a wrong-sign
/// edge: the matrix is then no M-matrix and the scheme may not be monotone.

#include <array>
#include <vector>

#include "core/tet_mesh.hpp"
#include "solver/dual_mesh.hpp"

namespace sbrm {

/// Per-tet absolute permeability K = diag(kh, kh, kv) [m^2].
struct Permeability {
  std::vector<double> kh, kv;  ///< size num_tets
};

/// T_ij per edge [m^3], from the dual faces (see above). Also returns, per tet, the 4x4 coefficients
/// through `tet_coeffs` when not null (for tests).
std::vector<double> edge_transmissibility(
    const TetMesh& mesh, const DualMesh& dual, const Permeability& k,
    std::vector<std::array<std::array<double, 4>, 4>>* tet_coeffs = nullptr);

/// The P1 Galerkin stiffness coefficient V grad N_i . K grad N_j of one tet (independent of the dual).
std::array<std::array<double, 4>, 4> galerkin_stiffness(const Vec3& a, const Vec3& b, const Vec3& c,
                                                        const Vec3& d, double kh, double kv);

struct WrongSignEdges {
  size_t total = 0;
  std::vector<size_t> per_region;  ///< an edge counts in every region with a tet on it
  size_t edges = 0;
};
WrongSignEdges count_wrong_sign_edges(const TetMesh& mesh, const DualMesh& dual,
                                      const std::vector<double>& trans);

}  // namespace sbrm
