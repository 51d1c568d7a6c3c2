#pragma once
/// \file impes.hpp
/// Two-phase incompressible immiscible flow (water, oil), IMPES: pressure by CVFEM with the total
/// mobility upwinded per edge, then the water saturation transported with those fluxes fixed
/// (transport.hpp: first- or second-order, explicit, adaptive implicit or implicit steps, all of
/// which keep S_w in [S_iw, 1] without clamping and conserve water).
/// Wells (wells.hpp): Dirichlet nodes, or Peaceman wells under rate or bottom-hole-pressure
/// control, each a node of the pressure system connected to its well nodes by WI lambda_t; a
/// well runs at whichever of its constraints binds and switches between them, logged.
/// Gravity and capillary pressure (paper eqs. 5 and 7; off by default, and in the paper's cases):
/// in the pressure equation as the known terms of the phase potentials, and in the transport by
/// the phase-upwinded explicit scheme of phase_transport.hpp.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/tet_mesh.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/phase_transport.hpp"
#include "solver/pressure_solver.hpp"
#include "solver/relperm.hpp"
#include "solver/transport.hpp"
#include "solver/wells.hpp"

namespace sbrm {

/// Where a run is: called after every step (the caller decides what to show and how often).
struct FlowProgress {
  double time = 0, end_time = 0;  ///< [s]
  size_t steps = 0;
};

struct FlowProblem {
  Permeability k;                   ///< per tet [m^2]
  std::vector<double> porosity;     ///< per tet [-]
  std::vector<double> dirichlet;    ///< per node: fixed pressure [Pa], NaN where free
  std::vector<double> inflow;       ///< per node: water injected through the boundary [m^3/s]
  double mu_w = 1e-3, mu_o = 1e-3;  ///< viscosities [Pa s]
  BrooksCorey relperm;
  double initial_sw = 0;
  std::vector<double> initial_sw_node;  ///< per node where given (regions' initial_sw), else initial_sw
  /// Dirichlet wells (their nodes also fixed in `dirichlet`) and Peaceman wells.
  std::vector<FlowWell> wells;
  double b_w = 1, b_o = 1;  ///< formation volume factors: surface volume = reservoir volume / B
  /// Gravity and capillary pressure (phase_transport.hpp); with either on, the transport is the
  /// explicit phase-upwinded scheme and `transport` below is not used.
  bool gravity = false;
  double rho_w = 1000, rho_o = 800, g = 9.80665;  ///< [kg/m^3], [m/s^2]
  double pc_entry = 0, pc_max = 0;                ///< Brooks-Corey p_e and the cap [Pa]; 0 = none
  double reference_pressure = 0;         ///< [Pa] at the highest node of a model with no fixed pressure
  double breakthrough_water_cut = 0.01;  ///< the producers' water cut that marks breakthrough
  double end_time = 0;                   ///< [s]
  bool fixed_pressure = false;           ///< solve the pressure once and keep it
  double cfl = 0.9;
  int outputs = 10;                 ///< snapshots at end_time * k / outputs, k = 1..outputs
  double solver_tolerance = 1e-10;  ///< relative residual of the pressure solves (CG)
  /// Ldlt (direct), Cg (CG + incomplete Cholesky), Amg (hypre BoomerAMG + CG) or Auto: chosen
  /// from the pressure system before the first solve, by size and structure, never by timing
  /// (the same model gets the same solver on every machine; choose_linear_solver in
  /// pressure_solver.hpp): up to 60k unknowns LDLT where its factorisation costs at most 1000
  /// flops per matrix nonzero (slab-like meshes), else CG+IC; above 60k BoomerAMG-CG where hypre
  /// is built in, else CG+IC.
  LinearSolver linear_solver = LinearSolver::Auto;
  /// The saturation transport: scheme and time stepping (transport.hpp); its cfl is `cfl` above.
  TransportOptions transport;
  std::function<void(const FlowProgress&)> progress;  ///< optional
};

struct FlowSnapshot {
  double time = 0;
  const std::vector<double>* pressure = nullptr;  ///< [Pa]
  const std::vector<double>* sw = nullptr;
};

/// One well (or the field) over the step ending at a report time: rates at surface conditions
/// [m^3/s], cumulative volumes [m^3] since t = 0.
struct WellReport {
  std::string name;
  bool injector = false;
  WellModel model = WellModel::Peaceman;
  WellControl control = WellControl::Pressure;
  double bhp = std::numeric_limits<double>::quiet_NaN();  ///< [Pa] (NaN for the field)
  double water_rate = 0, oil_rate = 0, injection_rate = 0, water_cut = 0;
  double cum_water = 0, cum_oil = 0, cum_injected = 0;
};
struct ProductionReport {
  double time = 0;  ///< [s]
  std::vector<WellReport> wells;
  WellReport field;  ///< every node: the wells, the inflow and outlet boundaries
};
/// A well's switch between its constraints.
struct WellEvent {
  double time = 0;  ///< [s]
  std::string well;
  WellControl from = WellControl::Rate, to = WellControl::Pressure;
  std::string why;
};

struct FlowResult {
  std::vector<double> pressure, sw;  ///< final, per node
  size_t steps = 0, pressure_solves = 0;
  double time = 0;
  double injected = 0, produced = 0, in_place_change = 0;  ///< water [m^3]
  /// Worst over the steps: |inj - prod - change| / max(inj, water in place at the start).
  double mass_balance_rel = 0;
  double sw_min = 1, sw_max = 0;     ///< over all steps and nodes
  double max_pressure_residual = 0;  ///< worst true relative residual of a pressure solve
  size_t max_solver_iterations = 0;
  double pressure_s = 0, transport_s = 0;
  WrongSignEdges wrong_sign;
  std::string solver;                               ///< the linear solver used, in words
  LinearSolver linear_solver = LinearSolver::Auto;  ///< the method used (Ldlt, Cg or Amg)
  std::string linear_solver_reason;                 ///< why: auto's figures, or the model's choice
  TransportScheme transport = TransportScheme::SecondOrder;
  TimeStepping time_stepping = TimeStepping::Adaptive;
  size_t implicit_nodes = 0;       ///< nodes updated implicitly (the most of any flow field)
  size_t cyclic_blocks = 0;        ///< strongly connected blocks among them (wrong-sign edges)
  size_t implicit_sweeps = 0;      ///< Gauss-Seidel sweeps those blocks took, in all
  double median_throughput_s = 0;  ///< median pore volume / outflow of the control volumes (first flow)
  bool phase_upwinding = false;    ///< gravity or capillarity on: the transport of phase_transport.hpp
  std::vector<FlowWell> wells;     ///< the problem's wells with their well indices
  std::vector<ProductionReport> production;  ///< at every report time
  std::vector<WellEvent> well_events;
  /// First time the producers' water cut reached breakthrough_water_cut (linear in time between
  /// the steps around it) [s]; NaN if it never did.
  double water_breakthrough_s = std::numeric_limits<double>::quiet_NaN();
};

/// Runs the flow to end_time; calls `snapshot` at each output time (and at t = 0).
FlowResult run_impes(const TetMesh& mesh, const DualMesh& dual, const FlowProblem& problem,
                     const std::function<void(const FlowSnapshot&)>& snapshot = {});

/// Per-tet Darcy velocity of the total flow -lambda_t K grad p, with lambda_t from the tet's mean Sw.
std::vector<Vec3> tet_velocities(const TetMesh& mesh, const FlowProblem& problem,
                                 const std::vector<double>& p, const std::vector<double>& sw);

}  // namespace sbrm
