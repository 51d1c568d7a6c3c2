#pragma once
/// \file impes.hpp
/// Two-phase incompressible immiscible flow (water, oil), IMPES: pressure by CVFEM with the total
/// mobility upwinded per edge, then the water saturation transported with those fluxes fixed
/// (transport.hpp: first- or second-order, explicit, adaptive implicit or implicit steps, all of
/// which keep S_w in [S_iw, 1] without clamping and conserve water).
/// Gravity and capillary pressure are not included (off in the paper's cases).

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/tet_mesh.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/pressure_solver.hpp"
#include "solver/relperm.hpp"
#include "solver/transport.hpp"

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
  double end_time = 0;          ///< [s]
  bool fixed_pressure = false;  ///< solve the pressure once and keep it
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

struct FlowResult {
  std::vector<double> pressure, sw;  ///< final, per node
  size_t steps = 0, pressure_solves = 0;
  double time = 0;
  double injected = 0, produced = 0, in_place_change = 0;  ///< water [m^3]
  double mass_balance_rel = 0;       ///< worst over the steps: |inj - prod - change| / inj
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
};

/// Runs the flow to end_time; calls `snapshot` at each output time (and at t = 0).
FlowResult run_impes(const TetMesh& mesh, const DualMesh& dual, const FlowProblem& problem,
                     const std::function<void(const FlowSnapshot&)>& snapshot = {});

/// Per-tet Darcy velocity of the total flow -lambda_t K grad p, with lambda_t from the tet's mean Sw.
std::vector<Vec3> tet_velocities(const TetMesh& mesh, const FlowProblem& problem,
                                 const std::vector<double>& p, const std::vector<double>& sw);

}  // namespace sbrm
