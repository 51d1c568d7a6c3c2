#pragma once
/// \file transport.hpp
/// The water-saturation transport of IMPES on the edge-based median-dual control volumes, with the
/// total fluxes of a pressure solve held fixed over a step.
///
/// Space (simulation.transport):
///   - first_order: single-point upstream weighting, f_w of the upstream node on each dual face.
///   - second_order (default): a limited linear reconstruction. The nodal gradient of S_w is the
///     volume-weighted mean of the P1 gradients of the tets around the node; on each edge the
///     upstream node's value is extrapolated to the edge midpoint (the dual face's centre in a
///     median dual), S_f = S_u + phi(a, b) / 2 with a = 2 grad S_u . (x_d - x_u) - (S_d - S_u),
///     b = S_d - S_u and van Leer's limiter phi = 2ab / (a + b) (0 unless a b > 0), so that S_f
///     lies between S_u and S_d. The difference of the water fluxes F f_w(S_f) - F f_w(S_u) is then
///     an antidiffusive flux that Zalesak's multidimensional flux-corrected transport limits (Zalesak
///     1979, in the algebraic edge-based form of Kuzmin, Moeller and Turek): each node's
///     saturation stays within the range of its own and its neighbours' saturations before the
///     step and of the first-order result, so the scheme creates no new extrema, keeps S_w in
///     [S_iw, 1] and conserves water exactly (every correction is a flux between two nodes).
///     This is the edge-based MUSCL reconstruction of the node-centred finite-volume methods for
///     reservoir flow (Carvalho, Willmersdorf and Lyra 2007; Durlofsky, Engquist and Osher 1992
///     for the upstream-biased limited reconstruction), with FCT as the multidimensional limiter.
///     In time: Heun's method, the two-stage strong-stability-preserving Runge-Kutta scheme
///     (Shu and Osher 1988), each stage a bounded forward-Euler step, so the step is bounded too.
///
/// Time (simulation.time_stepping):
///   - explicit: every node explicit; the step is the CFL-limited step of the smallest one.
///   - adaptive (default): the adaptive implicit method of reservoir simulation (Thomas and
///     Thurnau 1983): the nodes whose throughput time (pore volume / outflow) is below
///     `implicit_below` of the median are implicit (backward Euler, single-point upstream), the
///     others explicit, and the step is the CFL step of the explicit ones. A handful of tiny
///     control volumes (the slivers of a mesh) no longer sets the step of the whole model.
///   - implicit: every node backward Euler, first order in space; the step is controlled by the
///     largest saturation change (max_saturation_change) of the nodes whose throughput time is at
///     least implicit_below of the median (the few tiny ones next to a well fill in any step).
/// The implicit equations are solved in the order of the flow (Natvig and Lie 2008; Kwok and
/// Tchelepi 2007): with the fluxes fixed, a node's equation involves only its upstream neighbours,
/// so the nodes are taken in a topological order of the upstream graph, each a scalar monotone
/// equation (Newton with bisection), and the strongly connected components (Tarjan) that the
/// wrong-sign edges of a mesh can create are solved by nonlinear Gauss-Seidel sweeps.

#include <array>
#include <cstddef>
#include <string_view>
#include <vector>

#include "core/tet_mesh.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/fractional_flow.hpp"

namespace sbrm {

enum class TransportScheme { FirstOrder, SecondOrder };
enum class TimeStepping { Explicit, Adaptive, Implicit };

/// "first_order", "second_order"; "explicit", "adaptive", "implicit": the model file's names.
std::string_view to_string(TransportScheme scheme);
std::string_view to_string(TimeStepping stepping);
/// The inverses; they throw Error naming the valid choices.
TransportScheme parse_transport_scheme(std::string_view name);
TimeStepping parse_time_stepping(std::string_view name);

struct TransportOptions {
  TransportScheme scheme = TransportScheme::SecondOrder;
  TimeStepping stepping = TimeStepping::Adaptive;
  double cfl = 0.9;             ///< fraction of the stable explicit step taken, (0, 1]
  double implicit_below = 0.1;  ///< adaptive: implicit below this fraction of the median throughput time
  double max_saturation_change = 0.2;  ///< implicit: the largest change of S_w in a step (see above)
};

/// What one step moved: water injected and produced [m^3], the saturation change.
struct TransportStep {
  double dt = 0;  ///< the step taken [s]
  double injected = 0, produced = 0;
  double max_change = 0;       ///< largest |S_w change| of a node
  size_t implicit_sweeps = 0;  ///< Newton iterations and Gauss-Seidel sweeps of the cyclic implicit blocks
  size_t restarts = 0;         ///< halvings of the step where implicit blocks did not converge
};

class SaturationTransport {
 public:
  /// `pore` per node: the pore volume of the control volume [m^3]; `inflow` per node: water
  /// entering through the boundary [m^3/s]. Both are referenced, not copied.
  SaturationTransport(const TetMesh& mesh, const DualMesh& dual, const std::vector<double>& pore,
                      const std::vector<double>& inflow, const FractionalFlow& flow,
                      const TransportOptions& options);

  /// The total fluxes of a pressure solve: per edge from its first node to its second [m^3/s],
  /// per node the flow out of the model through a fixed-pressure node (`ext` > 0: water enters
  /// there, < 0: fluid leaves at the node's f_w). Both are referenced. Recomputes which nodes are
  /// implicit and their order.
  void set_flow(const std::vector<double>& flux, const std::vector<double>& ext);

  /// Advances `sw` by one step of at most dt_max: the scheme's stable step, or (implicit time
  /// stepping) the step its saturation-change control allows.
  TransportStep advance(std::vector<double>& sw, double dt_max);

  /// The CFL-limited explicit step of the explicit nodes at `sw` (infinite where none has outflow).
  double explicit_step(const std::vector<double>& sw) const;

  /// Water produced at each node in the last step [m^3] (its stages weighted as the step's).
  const std::vector<double>& produced_water() const { return produced_; }

  size_t implicit_nodes() const { return implicit_count_; }
  size_t cyclic_blocks() const { return cyclic_blocks_; }        ///< strongly connected implicit blocks
  double median_throughput_time() const { return tau_median_; }  ///< [s]
  const TransportOptions& options() const { return options_; }

 private:
  bool stage(const std::vector<double>& s, std::vector<double>& out, double dt, TransportStep& st);
  bool solve_implicit(const std::vector<double>& s, double dt, size_t& sweeps);
  bool newton_block(const std::vector<double>& s, double dt, Index begin, Index end, size_t& iterations);
  void antidiffuse(const std::vector<double>& s, double dt, std::vector<double>& out);

  const TetMesh& mesh_;
  const DualMesh& dual_;
  const std::vector<double>& pore_;
  const std::vector<double>& inflow_;
  double s_lo_;  // S_iw
  FractionalFlowTable slopes_;
  FractionalFlowCurve fw_curve_;
  TransportOptions options_;
  const std::vector<double>* flux_ = nullptr;
  const std::vector<double>* ext_ = nullptr;

  // Per dual edge (first, second): the nodal gradient's weights, grad S_first = sum over its edges
  // of w_first (S_second - S_first): w_first = sum over the edge's tets of V_T grad N_second / V,
  // V the volume of the tets around the node (the volume-weighted mean of the P1 gradients).
  std::vector<std::array<Vec3, 2>> gradient_weight_;
  std::vector<double> outflow_, water_in_;  // per node: O_i (to neighbours and produced), W_i
  std::vector<char> implicit_;              // per node
  std::vector<char> controlled_;            // per node: watched by the implicit step's change control
  std::vector<Index> local_;                // per node: its index in the block being solved, or kNone
  size_t implicit_count_ = 0, cyclic_blocks_ = 0;
  double tau_median_ = 0;
  // Implicit nodes in the order of the flow: blocks of block_nodes_[block_offsets_[b] ..
  // block_offsets_[b + 1]), a block of more than one node a strongly connected component.
  std::vector<Index> block_nodes_, block_offsets_;
  Csr in_edges_;  // per node: the edges whose flux enters it (index into dual.edges)
  // Every edge, oriented upstream -> downstream (as stored where the flux is 0), with |F|; for
  // the second order beside it what the reconstruction needs: x_d - x_u, the gradient weights of
  // u and d, and whether both ends are explicit nodes with pore volume and the edge carries flow.
  struct FlowEdge {
    Index u, d;
    double F;
  };
  // In single precision, streamed by the edge loops (they are bound by memory traffic): the
  // reconstruction only proposes the correction that the limiter then bounds, and the water
  // balance does not depend on it (each correction is a flux between two nodes).
  struct GradientWeights {
    float wu[3], wd[3];
  };
  struct EdgeVector {
    float dx[3];
  };
  std::vector<FlowEdge> flow_;
  std::vector<GradientWeights> recon_w_;
  std::vector<EdgeVector> recon_dx_;
  std::vector<char> explicit_pair_;
  // Work arrays.
  std::vector<double> fw_, ds_, sl_, snew_, s1_, s2_, lo_, hi_, pplus_, pminus_, anti_;
  std::vector<Vec3> node_grad_;
  mutable std::vector<double> step_lo_, step_hi_, step_lo1_, step_hi1_;  // explicit_step's work arrays
  std::vector<double> step_factor_;  // per node: cfl * pore / throughput flow (0: no flow)
  double dt_implicit_ = 0;           // implicit time stepping: the next step to try
  std::vector<double> produced_;     // per node: water produced in the last step [m^3]
  double stage_weight_ = 1;          // of a stage in the step (Heun: 1/2 each)
};

}  // namespace sbrm
