#pragma once
/// \file wells.hpp
/// Wells of the flow model: Dirichlet wells (the paper's: the well's nodes held at a pressure) and
/// Peaceman-type wells, whose nodes exchange fluid with the wellbore through a well index.
///
/// The well index of a vertex-centred control volume. Peaceman (1978) defined the equivalent
/// radius r_o of a grid block as the radius at which the steady radial (line-source) pressure
/// equals the block's computed pressure, and found it by writing the block's discrete flux
/// balance with the neighbours' pressures taken from the analytic solution. The same argument on
/// the CVFEM equations of a well node i, whose discrete balance is q_i = sum_j T_ij (p_j - p_i)
/// over its dual-mesh neighbours j, with p(r) = p_w + q' mu / (2 pi k) ln(r / r_w) per unit length
/// (q_i = q' L_i, L_i the well length inside the control volume), gives
///     ln r_o = (sum_j T_ij ln r_j - 2 pi k L_i) / sum_j T_ij,
///     WI_i = 2 pi k L_i / (ln(r_o / r_w) + skin),     q_i = WI_i lambda_t (p_w - p_i),
/// the sums over the neighbours not on the same well (those lie on the line source: the same
/// pressure), r_j their distance from the well axis. The picture is radial beside the well: at a
/// well's end node the neighbours more than 45 degrees past the plane normal to the well (which
/// see the tip's spherical flow), and any neighbour on the axis, are left out. This uses the scheme's own
/// coefficients T_ij, so it is the Peaceman radius of exactly this discretisation (vertex-centred, median
/// dual, unstructured), not a Cartesian block's 0.2 dx transplanted: on a structured mesh whose coefficients
/// are the 5-point stencil it gives r_o = e^(-pi/2) dx = 0.208 dx, Peaceman's first result (his exact value,
/// from the numerical solution, is 0.198 dx: the argument's stated accuracy is those 5% in r_o, about 1-2% in
/// WI). Anisotropy: with K restricted to the plane normal to the well direction d, K_perp (2x2), k = sqrt(det
/// K_perp) and r_j^2 = k dx^T K_perp^-1 dx for the neighbour's offset dx in that plane (Peaceman 1983's
/// transformation to an isotropic medium), where the well is an ellipse: r_o above is divided by (a + 1/a) /
/// 2, a = (k_2 / k_1)^(1/4) from the principal values of K_perp, to compare with the well radius (Peaceman's
/// anisotropic formula: 0.28 [(k_z/k_y)^(1/2) dy^2 + (k_y/k_z)^(1/2) dz^2]^(1/2) / [(k_z/k_y)^(1/4)
/// + (k_y/k_z)^(1/4)] for a well along x). k and K_perp are the volume-weighted means over the
/// tets around the node.

#include <limits>
#include <string>
#include <vector>

#include "core/tet_mesh.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"

namespace sbrm {

enum class WellModel { Dirichlet, Peaceman };
/// A Peaceman well's operating constraint: its rate or its bottom-hole pressure.
enum class WellControl { Rate, Pressure };

/// "dirichlet", "peaceman"; "rate", "pressure".
const char* to_string(WellModel m);
const char* to_string(WellControl c);

struct FlowWell {
  std::string name;
  bool injector = false;
  WellModel model = WellModel::Peaceman;
  std::vector<Index> nodes;  ///< the mesh nodes of the well (perforations)
  /// Peaceman wells: the constraints. The well runs at whichever binds (as Eclipse's
  /// WCONINJE/WCONPROD): an injector at `rate` unless its BHP would exceed `pressure`, a producer
  /// at `rate` unless its BHP would fall below `pressure`. NaN = no such constraint; one is given.
  double rate = std::numeric_limits<double>::quiet_NaN();  ///< [m^3/s], > 0: water in / liquid out
  bool surface_rate = true;  ///< `rate` at surface conditions (divided by B) or at reservoir conditions
  double pressure = std::numeric_limits<double>::quiet_NaN();  ///< [Pa] (Dirichlet: the nodes' pressure)
  double radius = 0.1, skin = 0;                               ///< [m], [-]
  /// Filled by peaceman_index: per node the well index [m^3] (times the total mobility
  /// [1/(Pa s)] gives the connection's coefficient), the equivalent radius [m] and the well length
  /// in the control volume [m].
  std::vector<double> index, r_o, length;
};

/// The well index of every node of `well` (above); `trans` the edge transmissibilities T_ij.
/// Throws InvalidInput naming the well and the node where the index is not positive (a well
/// radius above the equivalent radius, with the skin).
void peaceman_index(const TetMesh& mesh, const DualMesh& dual, const Permeability& k,
                    const std::vector<double>& trans, FlowWell& well);

}  // namespace sbrm
