#include "solver/transport.hpp"

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "core/error.hpp"

namespace sbrm {

std::string_view to_string(TransportScheme scheme) {
  return scheme == TransportScheme::FirstOrder ? "first_order" : "second_order";
}

std::string_view to_string(TimeStepping stepping) {
  switch (stepping) {
    case TimeStepping::Explicit:
      return "explicit";
    case TimeStepping::Adaptive:
      return "adaptive";
    case TimeStepping::Implicit:
      return "implicit";
  }
  return "adaptive";
}

TransportScheme parse_transport_scheme(std::string_view name) {
  if (name == "first_order") return TransportScheme::FirstOrder;
  if (name == "second_order") return TransportScheme::SecondOrder;
  throw Error("unknown transport scheme '" + std::string(name) + "': expected first_order or second_order");
}

TimeStepping parse_time_stepping(std::string_view name) {
  if (name == "explicit") return TimeStepping::Explicit;
  if (name == "adaptive") return TimeStepping::Adaptive;
  if (name == "implicit") return TimeStepping::Implicit;
  throw Error("unknown time stepping '" + std::string(name) + "': expected explicit, adaptive or implicit");
}

SaturationTransport::SaturationTransport(const TetMesh& m, const DualMesh& d, const std::vector<double>& pore,
                                         const std::vector<double>& inflow, const FractionalFlow& flow,
                                         const TransportOptions& options)
    : mesh_(m),
      dual_(d),
      pore_(pore),
      inflow_(inflow),
      s_lo_(flow.s_lo),
      slopes_(flow),
      fw_curve_(flow),
      options_(options) {
  const size_t np = m.points.size(), nt = m.tets.size();
  SBRM_REQUIRE(pore.size() == np && inflow.size() == np, "pore volumes and inflow must be given per node");
  if (options_.scheme == TransportScheme::SecondOrder) {
    std::vector<double> vol(np, 0.0);
    gradient_weight_.assign(d.edges.size(), {Vec3{}, Vec3{}});
    SBRM_REQUIRE(d.tet_edges.size() == nt, "the dual mesh must list the edges of every tet");
    for (size_t t = 0; t < nt; ++t) {
      const auto& v = m.tets[t];
      double V = 0;
      const auto g = p1_gradients(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]], &V);
      for (Index k : v) vol[k] += V;
      for (int k = 0; k < 6; ++k) {
        const int a = kTetEdges[k][0], b = kTetEdges[k][1];
        const Index e = d.tet_edges[t][k];
        const bool forward = d.edges[e][0] == v[a];
        gradient_weight_[e][0] += V * g[forward ? b : a];
        gradient_weight_[e][1] += V * g[forward ? a : b];
      }
    }
    for (size_t e = 0; e < d.edges.size(); ++e) {
      const Index i = d.edges[e][0], j = d.edges[e][1];
      gradient_weight_[e][0] = (vol[i] > 0 ? 1 / vol[i] : 0.0) * gradient_weight_[e][0];
      gradient_weight_[e][1] = (vol[j] > 0 ? 1 / vol[j] : 0.0) * gradient_weight_[e][1];
    }
    node_grad_.resize(np);
    for (auto* v : {&lo_, &hi_, &pplus_, &pminus_, &s1_, &s2_}) v->assign(np, 0.0);
  }
  for (auto* v : {&outflow_, &water_in_, &step_factor_, &fw_, &ds_, &sl_, &snew_, &produced_})
    v->assign(np, 0.0);
  implicit_.assign(np, 0);
  controlled_.assign(np, 0);
}

void SaturationTransport::set_flow(const std::vector<double>& flux, const std::vector<double>& ext) {
  const size_t np = pore_.size(), ne = dual_.edges.size();
  SBRM_CHECK(flux.size() == ne && ext.size() == np, "fluxes per edge and per node are needed");
  flux_ = &flux;
  ext_ = &ext;
  // Per node: O_i, the flow leaving (to neighbours, and produced), and W_i, water entering from
  // outside; the throughput flow is the larger of the leaving and the entering flows (as the
  // explicit step bounds it).
  std::vector<double> leave(np, 0.0), enter(np, 0.0);
  std::vector<Index> in_count(np + 1, 0), out_count(np + 1, 0);
  for (size_t e = 0; e < ne; ++e) {
    const double F = flux[e];
    if (F == 0) continue;
    const Index up = F > 0 ? dual_.edges[e][0] : dual_.edges[e][1];
    const Index down = F > 0 ? dual_.edges[e][1] : dual_.edges[e][0];
    leave[up] += std::abs(F);
    enter[down] += std::abs(F);
    ++in_count[down + 1];
    ++out_count[up + 1];
  }
  std::vector<double> tau(np, std::numeric_limits<double>::infinity());
  std::vector<double> finite;
  finite.reserve(np);
  for (size_t i = 0; i < np; ++i) {
    outflow_[i] = leave[i] + std::max(0.0, -ext[i]);
    water_in_[i] = inflow_[i] + std::max(0.0, ext[i]);
    const double o = std::max(outflow_[i], water_in_[i]);
    step_factor_[i] = o > 0 ? options_.cfl * pore_[i] / o : 0.0;
    if (o > 0 && pore_[i] > 0) {
      tau[i] = pore_[i] / o;
      finite.push_back(tau[i]);
    }
  }
  tau_median_ = 0;
  if (!finite.empty()) {
    std::nth_element(finite.begin(), finite.begin() + static_cast<long>(finite.size() / 2), finite.end());
    tau_median_ = finite[finite.size() / 2];
  }
  implicit_count_ = 0;
  for (size_t i = 0; i < np; ++i) {
    bool imp = false;
    if (options_.stepping == TimeStepping::Implicit)
      imp = pore_[i] > 0;
    else if (options_.stepping == TimeStepping::Adaptive)
      imp = tau[i] < options_.implicit_below * tau_median_;
    implicit_[i] = imp;
    implicit_count_ += imp;
    // The nodes the implicit step's change control watches: not those a step of the bulk would
    // fill at once (the adaptive mode's implicit ones).
    controlled_[i] = tau[i] >= options_.implicit_below * tau_median_;
  }
  flow_.clear();
  recon_w_.clear();
  recon_dx_.clear();
  explicit_pair_.clear();
  const bool second = options_.scheme == TransportScheme::SecondOrder;
  for (size_t e = 0; e < ne; ++e) {
    const double F = flux[e];
    const bool forward = F >= 0;
    const Index u = forward ? dual_.edges[e][0] : dual_.edges[e][1];
    const Index dn = forward ? dual_.edges[e][1] : dual_.edges[e][0];
    flow_.push_back({u, dn, std::abs(F)});
    if (second) {
      const Vec3 dx = mesh_.points[dn] - mesh_.points[u];
      const Vec3 wu = gradient_weight_[e][forward ? 0 : 1], wd = gradient_weight_[e][forward ? 1 : 0];
      const auto f = [](double v) { return static_cast<float>(v); };
      recon_w_.push_back({{f(wu.x), f(wu.y), f(wu.z)}, {f(wd.x), f(wd.y), f(wd.z)}});
      recon_dx_.push_back({{f(dx.x), f(dx.y), f(dx.z)}});
      explicit_pair_.push_back(F != 0 && !implicit_[u] && !implicit_[dn] && pore_[u] > 0 && pore_[dn] > 0);
    }
  }
  if (options_.scheme == TransportScheme::SecondOrder) anti_.assign(flow_.size(), 0.0);
  // The edges entering each node, and (for the order) those leaving it.
  for (size_t i = 0; i < np; ++i) {
    in_count[i + 1] += in_count[i];
    out_count[i + 1] += out_count[i];
  }
  in_edges_.offsets = in_count;
  in_edges_.cols.assign(in_count[np], 0);
  Csr out_edges;
  out_edges.offsets = out_count;
  out_edges.cols.assign(out_count[np], 0);
  {
    std::vector<Index> pi(in_count.begin(), in_count.end() - 1), po(out_count.begin(), out_count.end() - 1);
    for (size_t e = 0; e < ne; ++e) {
      const double F = flux[e];
      if (F == 0) continue;
      const Index up = F > 0 ? dual_.edges[e][0] : dual_.edges[e][1];
      const Index down = F > 0 ? dual_.edges[e][1] : dual_.edges[e][0];
      in_edges_.cols[pi[down]++] = static_cast<Index>(e);
      out_edges.cols[po[up]++] = static_cast<Index>(e);
    }
  }
  // The implicit nodes in the order of the flow: Tarjan's strongly connected components of the
  // graph upstream -> downstream restricted to implicit nodes (iterative). Tarjan emits a
  // component after every component reachable from it, i.e. downstream ones first: reversed
  // below.
  block_nodes_.clear();
  block_offsets_.assign(1, 0);
  cyclic_blocks_ = 0;
  if (implicit_count_ == 0) return;
  const auto other = [&](Index e, Index i) {
    return dual_.edges[e][0] == i ? dual_.edges[e][1] : dual_.edges[e][0];
  };
  std::vector<Index> index(np, kNone), low(np, 0), stack;
  std::vector<char> on_stack(np, 0);
  std::vector<std::pair<Index, Index>> call;  // (node, position in its out-edge list)
  Index counter = 0;
  std::vector<Index> emitted, emitted_offsets{0};
  for (size_t root = 0; root < np; ++root) {
    if (!implicit_[root] || index[root] != kNone) continue;
    call.push_back({static_cast<Index>(root), out_edges.offsets[root]});
    index[root] = low[root] = counter++;
    stack.push_back(static_cast<Index>(root));
    on_stack[root] = 1;
    while (!call.empty()) {
      auto& [v, pos] = call.back();
      if (pos < out_edges.offsets[v + 1]) {
        const Index w = other(out_edges.cols[pos++], v);
        if (!implicit_[w]) continue;
        if (index[w] == kNone) {
          index[w] = low[w] = counter++;
          stack.push_back(w);
          on_stack[w] = 1;
          call.push_back({w, out_edges.offsets[w]});
        } else if (on_stack[w]) {
          low[v] = std::min(low[v], index[w]);
        }
        continue;
      }
      const Index done = v;
      call.pop_back();
      if (!call.empty()) low[call.back().first] = std::min(low[call.back().first], low[done]);
      if (low[done] == index[done]) {
        Index w;
        do {
          w = stack.back();
          stack.pop_back();
          on_stack[w] = 0;
          emitted.push_back(w);
        } while (w != done);
        emitted_offsets.push_back(static_cast<Index>(emitted.size()));
      }
    }
  }
  const size_t nb = emitted_offsets.size() - 1;
  block_nodes_.reserve(emitted.size());
  for (size_t b = nb; b-- > 0;) {
    block_nodes_.insert(block_nodes_.end(), emitted.begin() + emitted_offsets[b],
                        emitted.begin() + emitted_offsets[b + 1]);
    block_offsets_.push_back(static_cast<Index>(block_nodes_.size()));
    cyclic_blocks_ += emitted_offsets[b + 1] - emitted_offsets[b] > 1;
  }
}

double SaturationTransport::explicit_step(const std::vector<double>& sw) const {
  SBRM_CHECK(flux_ != nullptr, "set_flow must come before a transport step");
  const std::vector<double>& ext = *ext_;
  const size_t np = sw.size();
  // The saturations the update of each explicit node mixes: its own, its upstream neighbours'
  // (any value of [S_iw, 1] for an implicit one, not known before it is solved), 1 where water
  // enters. For Heun's second stage, the values after the first: by the limiter's bounds, each
  // lies in the range of its node's and all its neighbours' values before it (and 1 where water
  // enters it, [S_iw, 1] next to an implicit node), so that stage mixes that range over the node
  // and its upstream neighbours: one step bounds both stages.
  const bool two_stages = options_.scheme == TransportScheme::SecondOrder;
  std::vector<double>& lo = step_lo_;
  std::vector<double>& hi = step_hi_;
  lo.resize(np);
  hi.resize(np);
  for (size_t i = 0; i < np; ++i) {
    lo[i] = hi[i] = sw[i];
    if (inflow_[i] > 0 || ext[i] > 0) hi[i] = 1.0;
    if (implicit_[i]) {
      lo[i] = std::min(lo[i], s_lo_);
      hi[i] = 1.0;
    }
  }
  if (!two_stages) {
    for (const FlowEdge& fe : flow_) {
      lo[fe.d] = std::min(lo[fe.d], implicit_[fe.u] ? s_lo_ : sw[fe.u]);
      hi[fe.d] = implicit_[fe.u] ? 1.0 : std::max(hi[fe.d], sw[fe.u]);
    }
  } else {
    std::vector<double>& lo1 = step_lo1_;
    std::vector<double>& hi1 = step_hi1_;
    lo1 = lo;
    hi1 = hi;
    for (const FlowEdge& fe : flow_) {  // the first stage's range: the node and all neighbours
      lo1[fe.d] = std::min(lo1[fe.d], lo[fe.u]);
      hi1[fe.d] = std::max(hi1[fe.d], hi[fe.u]);
      lo1[fe.u] = std::min(lo1[fe.u], sw[fe.d]);
      hi1[fe.u] = std::max(hi1[fe.u], sw[fe.d]);
    }
    lo = lo1;
    hi = hi1;
    for (const FlowEdge& fe : flow_) {  // what the second stage mixes: the node and its upstream ones
      lo[fe.d] = std::min(lo[fe.d], lo1[fe.u]);
      hi[fe.d] = std::max(hi[fe.d], hi1[fe.u]);
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < np; ++i) {
    if (implicit_[i] || !(step_factor_[i] > 0)) continue;
    const double L = slopes_.max_slope(lo[i], hi[i]);
    if (L > 0) dt = std::min(dt, step_factor_[i] / L);
  }
  return dt;
}

// One backward-Euler equation of node i: pore/dt (x - s_i) + O_i f(x) = W_i + sum_in |F| f(S_up),
// S_up the new value of an implicit upstream node (fw_ holds it), the old one of an explicit one.
// g(x) is increasing; its root lies between (R - O)/a and R/a, and, where the flows balance, in
// the range of s_i, the upstream saturations and 1 where water enters. Newton with bisection.
bool SaturationTransport::solve_implicit(const std::vector<double>& s, double dt, size_t& sweeps) {
  const std::vector<double>& flux = *flux_;
  const auto solve_node = [&](Index i) {
    const double a = pore_[i] / dt;
    double R = a * s[i] + water_in_[i];
    double lo = s[i], hi = s[i];
    if (water_in_[i] > 0) hi = 1.0;
    for (Index k = in_edges_.offsets[i]; k < in_edges_.offsets[i + 1]; ++k) {
      const Index e = in_edges_.cols[k];
      const Index up = dual_.edges[e][0] == i ? dual_.edges[e][1] : dual_.edges[e][0];
      R += std::abs(flux[e]) * fw_[up];
      lo = std::min(lo, snew_[up]);
      hi = std::max(hi, snew_[up]);
    }
    const double O = outflow_[i];
    const auto g = [&](double x) { return a * x + O * fw_curve_(x) - R; };
    if (!(g(lo) <= 0 && g(hi) >= 0)) {  // the flows do not quite balance: the wide bracket
      lo = (R - O) / a;
      hi = R / a;
    }
    double x = std::clamp(s[i], lo, hi);
    for (int it = 0; it < 200; ++it) {
      const double gx = g(x);
      if (gx == 0) break;
      if (gx > 0)
        hi = x;
      else
        lo = x;
      double xn = x - gx / (a + O * fw_curve_.slope(x));
      if (!(xn > lo && xn < hi)) xn = 0.5 * (lo + hi);
      if (std::abs(xn - x) <= 1e-16 * std::max(1.0, std::abs(x)) || hi - lo <= 1e-16) {
        x = xn;
        break;
      }
      x = xn;
    }
    return x;
  };
  for (size_t b = 0; b + 1 < block_offsets_.size(); ++b) {
    const Index begin = block_offsets_[b], end = block_offsets_[b + 1];
    if (end - begin == 1) {
      const Index i = block_nodes_[begin];
      snew_[i] = solve_node(i);
      fw_[i] = fw_curve_(snew_[i]);
      continue;
    }
    // A cycle of the upstream graph: Newton's method on the block's equations, the Jacobian a
    // column-diagonally dominant M-matrix (each column's off-diagonal flows leave its node)
    // factorised by sparse LU; where Newton stalls at a kink of the tabulated f_w, nonlinear
    // Gauss-Seidel sweeps finish (they converge, slowly, for any step).
    bool converged = newton_block(s, dt, begin, end, sweeps);
    for (int sweep = 0; sweep < 100 && !converged; ++sweep) {
      ++sweeps;
      double change = 0;
      for (Index k = begin; k < end; ++k) {
        const Index i = block_nodes_[k];
        const double x = solve_node(i);
        change = std::max(change, std::abs(x - snew_[i]));
        snew_[i] = x;
        fw_[i] = fw_curve_(x);
      }
      converged = change <= 1e-15;
    }
    if (!converged) return false;
  }
  return true;
}

namespace {
constexpr int kDirectBlock = 2000;  // implicit blocks up to this many nodes: sparse LU, else BiCGSTAB
}  // namespace

bool SaturationTransport::newton_block(const std::vector<double>& s, double dt, Index begin, Index end,
                                       size_t& iterations) {
  const std::vector<double>& flux = *flux_;
  const Index n = end - begin;
  if (local_.size() != pore_.size()) local_.assign(pore_.size(), kNone);
  for (Index k = 0; k < n; ++k) local_[block_nodes_[begin + k]] = k;
  Eigen::SparseMatrix<double> J(n, n);
  Eigen::VectorXd r(n);
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  bool converged = false, analysed = false;
  for (int it = 0; it < 30 && !converged; ++it) {
    ++iterations;
    entries.clear();
    for (Index k = 0; k < n; ++k) {
      const Index i = block_nodes_[begin + k];
      const double a = pore_[i] / dt, x = snew_[i];
      double rk = a * (x - s[i]) + outflow_[i] * fw_[i] - water_in_[i];
      entries.emplace_back(k, k, a + outflow_[i] * fw_curve_.slope(x));
      for (Index q = in_edges_.offsets[i]; q < in_edges_.offsets[i + 1]; ++q) {
        const Index e = in_edges_.cols[q];
        const Index up = dual_.edges[e][0] == i ? dual_.edges[e][1] : dual_.edges[e][0];
        const double F = std::abs(flux[e]);
        rk -= F * fw_[up];
        if (local_[up] != kNone) entries.emplace_back(k, local_[up], -F * fw_curve_.slope(snew_[up]));
      }
      r[k] = rk;
    }
    J.setFromTriplets(entries.begin(), entries.end());
    Eigen::VectorXd dx;
    if (n <= kDirectBlock) {  // small blocks: sparse LU
      if (!analysed) {
        lu.analyzePattern(J);
        analysed = true;
      }
      lu.factorize(J);
      if (lu.info() != Eigen::Success) break;
      dx = lu.solve(r);
    } else {  // large ones (a mesh whose wrong-sign edges chain every node): BiCGSTAB + ILUT
      Eigen::BiCGSTAB<Eigen::SparseMatrix<double>, Eigen::IncompleteLUT<double>> it_solver;
      it_solver.setTolerance(1e-14);
      it_solver.setMaxIterations(500);
      it_solver.compute(J);
      if (it_solver.info() != Eigen::Success) break;
      dx = it_solver.solve(r);
      if (it_solver.info() != Eigen::Success) break;
    }
    // Appleyard's chop: no saturation moves by more than 0.2 in an iteration, and none leaves
    // [S_iw, 1] by more than rounding (where f_w is flat Newton would overshoot far).
    double change = 0;
    for (Index k = 0; k < n; ++k) {
      const Index i = block_nodes_[begin + k];
      const double x = std::clamp(snew_[i] - std::clamp(dx[k], -0.2, 0.2), s_lo_ - 1e-12, 1.0 + 1e-12);
      change = std::max(change, std::abs(x - snew_[i]));
      snew_[i] = x;
      fw_[i] = fw_curve_(x);
    }
    converged = change <= 1e-13;
  }
  for (Index k = 0; k < n; ++k) local_[block_nodes_[begin + k]] = kNone;
  return converged;
}

// Zalesak's limiter on the antidiffusive fluxes F (f(S_f) - f(S_u)) of the edges between two
// explicit nodes. On entry `out` holds the first-order result, node_grad_ the nodal gradients
// and lo_/hi_ the range of each node's and its neighbours' saturations before the stage and of
// its first-order result: the bounds the correction keeps.
void SaturationTransport::antidiffuse(const std::vector<double>& s, double dt, std::vector<double>& out) {
  const size_t np = s.size();
  std::fill(pplus_.begin(), pplus_.end(), 0.0);
  std::fill(pminus_.begin(), pminus_.end(), 0.0);
  for (size_t k = 0; k < flow_.size(); ++k) {
    if (!explicit_pair_[k]) {
      anti_[k] = 0;
      continue;
    }
    const Index u = flow_[k].u, d = flow_[k].d;
    const float* dx = recon_dx_[k].dx;
    const Vec3& g = node_grad_[u];
    const double b = s[d] - s[u];
    const double a = 2 * (g.x * dx[0] + g.y * dx[1] + g.z * dx[2]) - b;
    const double phi = a * b > 0 ? 2 * a * b / (a + b) : 0.0;
    const double A = flow_[k].F * (fw_curve_(s[u] + 0.5 * phi) - fw_[u]);  // from u to d
    anti_[k] = A;
    if (A > 0) {
      pplus_[d] += A;
      pminus_[u] -= A;
    } else {
      pminus_[d] += A;
      pplus_[u] -= A;
    }
  }
  // R+ and R-: the fractions of the incoming positive and negative corrections each node takes.
  for (size_t i = 0; i < np; ++i) {
    const double qp = pore_[i] * (hi_[i] - out[i]) / dt, qm = pore_[i] * (lo_[i] - out[i]) / dt;
    pplus_[i] = pplus_[i] > 0 ? std::min(1.0, std::max(0.0, qp) / pplus_[i]) : 0.0;
    pminus_[i] = pminus_[i] < 0 ? std::min(1.0, std::min(0.0, qm) / pminus_[i]) : 0.0;
  }
  std::fill(ds_.begin(), ds_.end(), 0.0);
  for (size_t k = 0; k < flow_.size(); ++k) {
    const double A = anti_[k];
    if (A == 0) continue;
    const Index u = flow_[k].u, d = flow_[k].d;
    const double alpha = A > 0 ? std::min(pplus_[d], pminus_[u]) : std::min(pplus_[u], pminus_[d]);
    ds_[u] -= alpha * A;
    ds_[d] += alpha * A;
  }
  for (size_t i = 0; i < np; ++i)
    if (ds_[i] != 0) out[i] += dt * ds_[i] / pore_[i];
}

// One forward-Euler stage from s into out (implicit nodes backward Euler), the water moved.
bool SaturationTransport::stage(const std::vector<double>& s, std::vector<double>& out, double dt,
                                TransportStep& st) {
  const std::vector<double>& ext = *ext_;
  const size_t np = s.size();
  for (size_t i = 0; i < np; ++i) fw_[i] = fw_curve_(s[i]);
  if (implicit_count_ > 0) {
    std::copy(s.begin(), s.end(), snew_.begin());
    if (!solve_implicit(s, dt, st.implicit_sweeps)) return false;
  }
  std::fill(ds_.begin(), ds_.end(), 0.0);
  const bool second =
      options_.scheme == TransportScheme::SecondOrder && options_.stepping != TimeStepping::Implicit;
  if (!second) {
    for (const FlowEdge& fe : flow_) {
      const double w = fe.F * fw_[fe.u];
      ds_[fe.u] -= w;
      ds_[fe.d] += w;
    }
  } else {  // the same, and the nodal gradients and the neighbours' ranges of the reconstruction
    std::fill(node_grad_.begin(), node_grad_.end(), Vec3{});
    std::copy(s.begin(), s.end(), lo_.begin());
    std::copy(s.begin(), s.end(), hi_.begin());
    for (size_t k = 0; k < flow_.size(); ++k) {
      const Index u = flow_[k].u, d = flow_[k].d;
      const double w = flow_[k].F * fw_[u];
      ds_[u] -= w;
      ds_[d] += w;
      const double su = s[u], sd = s[d], diff = sd - su;
      const GradientWeights& w8 = recon_w_[k];
      Vec3& gu = node_grad_[u];
      Vec3& gd = node_grad_[d];
      gu.x += diff * w8.wu[0];
      gu.y += diff * w8.wu[1];
      gu.z += diff * w8.wu[2];
      gd.x -= diff * w8.wd[0];
      gd.y -= diff * w8.wd[1];
      gd.z -= diff * w8.wd[2];
      lo_[u] = std::min(lo_[u], sd);
      hi_[u] = std::max(hi_[u], sd);
      lo_[d] = std::min(lo_[d], su);
      hi_[d] = std::max(hi_[d], su);
    }
  }
  double inj = 0, prod = 0;
  for (size_t i = 0; i < np; ++i) {
    double q = inflow_[i];        // water through the inflow boundary
    if (ext[i] > 0) q += ext[i];  // injected at a fixed-pressure node (water)
    inj += q;
    if (ext[i] < 0) {
      const double pw = -ext[i] * fw_[i];  // produced by fractional flow
      q -= pw;
      prod += pw;
      produced_[i] += stage_weight_ * dt * pw;
    }
    ds_[i] += q;
  }
  for (size_t i = 0; i < np; ++i) {
    if (implicit_[i])
      out[i] = snew_[i];
    else if (pore_[i] > 0)
      out[i] = s[i] + dt * ds_[i] / pore_[i];
    else
      out[i] = s[i];
  }
  if (second) {
    for (size_t i = 0; i < np; ++i) {
      lo_[i] = std::min(lo_[i], out[i]);
      hi_[i] = std::max(hi_[i], out[i]);
    }
    antidiffuse(s, dt, out);
  }
  st.injected += dt * inj;
  st.produced += dt * prod;
  return true;
}

TransportStep SaturationTransport::advance(std::vector<double>& sw, double dt_max) {
  SBRM_CHECK(flux_ != nullptr, "set_flow must come before a transport step");
  const size_t np = sw.size();
  TransportStep st;
  const auto finish = [&](const std::vector<double>& next) {
    for (size_t i = 0; i < np; ++i) {
      st.max_change = std::max(st.max_change, std::abs(next[i] - sw[i]));
      sw[i] = next[i];
    }
  };
  if (options_.stepping == TimeStepping::Implicit) {
    if (!(dt_implicit_ > 0)) {  // the first step: the explicit step of a median control volume
      const double L = slopes_.max_slope(s_lo_, 1.0);
      dt_implicit_ = tau_median_ > 0 && L > 0 ? options_.cfl * tau_median_ / L : dt_max;
    }
    double dt = std::min(dt_max, dt_implicit_);
    stage_weight_ = 1;
    for (int attempt = 0;; ++attempt) {
      TransportStep trial;
      std::fill(produced_.begin(), produced_.end(), 0.0);
      const bool ok = stage(sw, sl_, dt, trial);
      double change = 0;
      for (size_t i = 0; ok && i < np; ++i)
        if (controlled_[i]) change = std::max(change, std::abs(sl_[i] - sw[i]));
      const double target = options_.max_saturation_change;
      if (attempt < 60 && (!ok || change > 1.5 * target)) {
        dt *= ok ? std::max(0.1, 0.9 * target / change) : 0.5;
        dt_implicit_ = dt;
        continue;
      }
      if (!ok) throw NotConverged("the implicit saturation update did not converge even at tiny steps");
      st.injected = trial.injected;
      st.produced = trial.produced;
      st.implicit_sweeps = trial.implicit_sweeps;
      st.dt = dt;
      // The next step: towards the change the control aims at, at most doubled. A step cut to
      // reach a report time does not shrink the next one.
      const double grow = change > 0 ? std::clamp(0.9 * target / change, 0.2, 2.0) : 2.0;
      if (dt >= dt_implicit_ * (1 - 1e-12) || grow < 1) dt_implicit_ = dt * grow;
      finish(sl_);
      return st;
    }
  }
  double dt = std::min(dt_max, explicit_step(sw));
  SBRM_REQUIRE(std::isfinite(dt) && dt > 0, "the explicit step is not finite: no flow and no time limit");
  if (options_.scheme == TransportScheme::FirstOrder) {
    stage_weight_ = 1;
    for (int attempt = 0;; ++attempt) {
      TransportStep trial;
      std::fill(produced_.begin(), produced_.end(), 0.0);
      if (stage(sw, sl_, dt, trial)) {
        st = trial;
        break;
      }
      if (attempt > 60)
        throw NotConverged("the implicit saturation update did not converge even at tiny steps");
      dt *= 0.5;
    }
    st.dt = dt;
    finish(sl_);
    return st;
  }
  // Heun (SSP-RK2): s1 = E(s), s2 = E(s1), s_new = (s + s2) / 2; explicit_step bounds both
  // stages. A step whose implicit blocks do not converge is halved.
  size_t restarts = 0;
  stage_weight_ = 0.5;
  for (int attempt = 0;; ++attempt) {
    TransportStep a, b;
    std::fill(produced_.begin(), produced_.end(), 0.0);
    const bool ok = stage(sw, s1_, dt, a) && stage(s1_, s2_, dt, b);
    if (!ok) {
      ++restarts;
      if (attempt > 60)
        throw NotConverged("the implicit saturation update did not converge even at tiny steps");
      dt *= 0.5;
      continue;
    }
    for (size_t i = 0; i < np; ++i) s2_[i] = 0.5 * (sw[i] + s2_[i]);
    st.injected = 0.5 * (a.injected + b.injected);
    st.produced = 0.5 * (a.produced + b.produced);
    st.implicit_sweeps = a.implicit_sweeps + b.implicit_sweeps;
    st.restarts = restarts;
    st.dt = dt;
    finish(s2_);
    return st;
  }
}

}  // namespace sbrm
