#pragma once
/// \file phase_transport.hpp
/// The water-saturation transport with gravity and capillary pressure (paper eqs. 5 and 7): each
/// phase upstream-weighted by its own potential, explicit, first order.
///
/// With the total flux F of a pressure solve fixed over the step, the water flux through the dual
/// face of edge i -> j is (the fractional-flow form of two-phase flow)
///     F_w = lambda_w / (lambda_w + lambda_o) (F + lambda_o T G),
///     G = (Phi_w,i - Phi_w,j) - (Phi_o,i - Phi_o,j) = (rho_w - rho_o) g (z_i - z_j) - (p_c,i - p_c,j),
/// with the phase potentials Phi_a = p_a + rho_a g z (z up) and p_w = p_o - p_c. Each mobility
/// is taken from the upstream node of its own phase (Brenier and Jaffre 1991): when F >= 0 and
/// G >= 0 water flows i -> j (upstream i) and oil is upstream at i if F - lambda_w(S_i) T G >= 0,
/// else at j; when G < 0, oil is upstream at i and water at i if F + lambda_o(S_i) T G >= 0; the
/// cases F < 0 are the mirror images. Water and oil may then flow in opposite directions through
/// one face (gravity segregation, capillary imbibition), and F_w + F_o = F always.
/// The scheme is explicit and first order; its step is cfl times the stable step of the
/// monotone scheme, pore_i / sum_faces |dF_w / dS_i|, the derivative taken numerically at the
/// step's start; a step whose saturations leave [S_iw, 1] is halved and redone. Every face flux
/// leaves one control volume and enters the other; the rounding-sized imbalance of the total flux
/// at a node is taken out at the node's f_w (so a control volume full of water stays so) and
/// counted as water injected or produced there (rounding-sized: 1e-13 m^3 over the OPM gravity
/// column's 60 days), so the water balance stays exact.
/// Capillary pressure is Brooks and Corey's p_c = p_e S_e^(-1/lambda) (the lambda of the relative
/// permeabilities), capped at p_c,max (the curve is infinite at S_e = 0).

#include <vector>

#include "core/tet_mesh.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/fractional_flow.hpp"
#include "solver/transport.hpp"

namespace sbrm {

struct PhaseProperties {
  Mobility mobility;
  bool gravity = false;
  double rho_w = 1000, rho_o = 800;  ///< [kg/m^3]
  double g = 9.80665;                ///< [m/s^2]
  double pc_entry = 0;               ///< Brooks-Corey entry pressure p_e [Pa]; 0 = no capillary pressure
  double pc_max = 0;                 ///< cap of p_c [Pa]

  bool capillary() const { return pc_entry > 0; }
  /// p_c(S_w) [Pa]: min(p_c,max, p_e S_e^(-1/lambda)); 0 without capillary pressure.
  double pc(double sw) const;
  /// rho_a g where gravity is on, else 0.
  double gw() const { return gravity ? rho_w * g : 0.0; }
  double go() const { return gravity ? rho_o * g : 0.0; }
};

class PhaseTransport {
 public:
  /// `trans` per edge T_ij [m^3]; `pore` per node [m^3]; `inflow` per node: water entering
  /// through the boundary [m^3/s]. All are referenced, not copied.
  PhaseTransport(const TetMesh& mesh, const DualMesh& dual, const std::vector<double>& trans,
                 const std::vector<double>& pore, const std::vector<double>& inflow,
                 const PhaseProperties& phases, double cfl);

  /// The total fluxes per edge and the external flow per node, as SaturationTransport::set_flow.
  void set_flow(const std::vector<double>& flux, const std::vector<double>& ext);
  /// One explicit step of at most dt_max.
  TransportStep advance(std::vector<double>& sw, double dt_max);
  /// Water produced at each node in the last step [m^3].
  const std::vector<double>& produced_water() const { return produced_; }

  /// The water flux of one face (above) [m^3/s]: total flux F i -> j, transmissibility T,
  /// saturations and heights of both ends.
  double water_flux(double F, double T, double si, double sj, double zi, double zj) const;

 private:
  // The rate of change of the water volume per node at `s` [m^3/s]; injected and produced rates.
  void rates(const std::vector<double>& s, std::vector<double>& ds, double& inj, double& prod);

  const TetMesh& mesh_;
  const DualMesh& dual_;
  const std::vector<double>& trans_;
  const std::vector<double>& pore_;
  const std::vector<double>& inflow_;
  PhaseProperties ph_;
  double cfl_;
  const std::vector<double>* flux_ = nullptr;
  const std::vector<double>* ext_ = nullptr;
  std::vector<double> ds_, next_, produced_, pw_, deriv_, delta_;  // delta_: the flux's imbalance per node
};

}  // namespace sbrm
