#include "solver/transport.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace sbrm {

std::string_view to_string(TransportScheme scheme) {
  return scheme == TransportScheme::FirstOrder ? "first_order" : "second_order";
}

std::string_view to_string(TimeStepping stepping) {
  switch (stepping) {
    case TimeStepping::Explicit: return "explicit";
    case TimeStepping::Adaptive: return "adaptive";
    case TimeStepping::Implicit: return "implicit";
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
    : mesh_(m), dual_(d), pore_(pore), inflow_(inflow), s_lo_(flow.s_lo), slopes_(flow), fw_curve_(flow), options_(options) {
  const size_t np = m.points.size(), nt = m.tets.size(), ne = d.edges.size();
  SBRM_REQUIRE(pore.size() == np && inflow.size() == np, "pore volumes and inflow must be given per node");
  if (options_.scheme == TransportScheme::SecondOrder) {
    grad_.resize(nt);
    tet_volume_.resize(nt);
    std::vector<double> vol(np, 0.0);
    for (size_t t = 0; t < nt; ++t) {
      const auto& v = m.tets[t];
      grad_[t] = p1_gradients(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]], &tet_volume_[t]);
      for (Index k : v) vol[k] += tet_volume_[t];
    }
    inv_node_volume_.resize(np);
    for (size_t i = 0; i < np; ++i) inv_node_volume_[i] = vol[i] > 0 ? 1.0 / vol[i] : 0.0;
    node_grad_.resize(np);
    anti_.assign(ne, 0.0);
    for (auto* v : {&lo_, &hi_, &pplus_, &pminus_, &s1_, &s2_}) v->assign(np, 0.0);
  }
  for (auto* v : {&outflow_, &water_in_, &fw_, &ds_, &sl_, &snew_}) v->assign(np, 0.0);
  implicit_.assign(np, 0);
}

void SaturationTransport::set_flow(const std::vector<double>& flux, const std::vector<double>& ext) {
  const size_t np = pore_.size(), ne = dual_.edges.size();
  SBRM_REQUIRE(flux.size() == ne && ext.size() == np, "fluxes per edge and per node are needed");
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
  }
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
  const auto other = [&](Index e, Index i) { return dual_.edges[e][0] == i ? dual_.edges[e][1] : dual_.edges[e][0]; };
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
  SBRM_REQUIRE(flux_ != nullptr, "set_flow must come before a transport step");
  const std::vector<double>& flux = *flux_;
  const std::vector<double>& ext = *ext_;
  const size_t np = sw.size();
  // The saturations the update of each explicit node mixes: its own, its upstream neighbours'
  // (any value of [S_iw, 1] for an implicit one, not known before it is solved), 1 where water
  // enters. As in the first-order scheme's bound, the outflow counts every flux leaving.
  std::vector<double>& lo = step_lo_;
  std::vector<double>& hi = step_hi_;
  std::vector<double>& leave = step_leave_;
  lo.resize(np);
  hi.resize(np);
  leave.assign(np, 0.0);
  for (size_t i = 0; i < np; ++i) {
    lo[i] = hi[i] = sw[i];
    if (inflow_[i] > 0 || ext[i] > 0) hi[i] = 1.0;
  }
  const double s_low = s_lo_;
  for (size_t e = 0; e < flux.size(); ++e) {
    const Index i = dual_.edges[e][0], j = dual_.edges[e][1];
    const Index up = flux[e] >= 0 ? i : j, down = flux[e] >= 0 ? j : i;
    leave[up] += std::abs(flux[e]);
    if (implicit_[up]) {
      lo[down] = std::min(lo[down], s_low);
      hi[down] = 1.0;
    } else {
      lo[down] = std::min(lo[down], sw[up]);
      hi[down] = std::max(hi[down], sw[up]);
    }
  }
  double dt = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < np; ++i) {
    if (implicit_[i]) continue;
    const double o = std::max(leave[i] + std::max(0.0, -ext[i]), inflow_[i] + std::max(0.0, ext[i]));
    const double L = slopes_.max_slope(lo[i], hi[i]);
    if (o > 0 && L > 0) dt = std::min(dt, options_.cfl * pore_[i] / (o * L));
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
    // A cycle of the upstream graph: nonlinear Gauss-Seidel until no value moves.
    bool converged = false;
    for (int sweep = 0; sweep < 500 && !converged; ++sweep) {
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

// Zalesak's limiter on the antidiffusive fluxes F (f(S_f) - f(S_u)) of the edges between two
// explicit nodes; `out` holds the first-order result on entry.
void SaturationTransport::antidiffuse(const std::vector<double>& s, double dt, std::vector<double>& out) {
  const std::vector<double>& flux = *flux_;
  const size_t np = s.size(), ne = flux.size(), nt = mesh_.tets.size();
  std::fill(node_grad_.begin(), node_grad_.end(), Vec3{});
  for (size_t t = 0; t < nt; ++t) {
    const auto& v = mesh_.tets[t];
    const auto& g = grad_[t];
    const Vec3 gt = s[v[0]] * g[0] + s[v[1]] * g[1] + s[v[2]] * g[2] + s[v[3]] * g[3];
    for (Index k : v) node_grad_[k] += tet_volume_[t] * gt;
  }
  for (size_t i = 0; i < np; ++i) {
    node_grad_[i] = inv_node_volume_[i] * node_grad_[i];
    lo_[i] = std::min(s[i], out[i]);
    hi_[i] = std::max(s[i], out[i]);
    pplus_[i] = pminus_[i] = 0;
  }
  for (size_t e = 0; e < ne; ++e) {
    const Index i = dual_.edges[e][0], j = dual_.edges[e][1];
    lo_[i] = std::min({lo_[i], s[j], out[j]});
    hi_[i] = std::max({hi_[i], s[j], out[j]});
    lo_[j] = std::min({lo_[j], s[i], out[i]});
    hi_[j] = std::max({hi_[j], s[i], out[i]});
    anti_[e] = 0;
    const double F = flux[e];
    if (F == 0 || implicit_[i] || implicit_[j] || pore_[i] <= 0 || pore_[j] <= 0) continue;
    const Index u = F > 0 ? i : j, d = F > 0 ? j : i;
    const double b = s[d] - s[u];
    const double a = 2 * dot(node_grad_[u], mesh_.points[d] - mesh_.points[u]) - b;
    const double phi = a * b > 0 ? 2 * a * b / (a + b) : 0.0;
    const double A = std::abs(F) * (fw_curve_(s[u] + 0.5 * phi) - fw_[u]);  // from u to d
    const double Aij = u == i ? A : -A;  // from i to j
    anti_[e] = Aij;
    pplus_[j] += std::max(0.0, Aij);
    pminus_[j] += std::min(0.0, Aij);
    pplus_[i] += std::max(0.0, -Aij);
    pminus_[i] += std::min(0.0, -Aij);
  }
  // R+ and R-: the fractions of the incoming positive and negative corrections each node takes.
  for (size_t i = 0; i < np; ++i) {
    const double qp = pore_[i] * (hi_[i] - out[i]) / dt, qm = pore_[i] * (lo_[i] - out[i]) / dt;
    pplus_[i] = pplus_[i] > 0 ? std::min(1.0, std::max(0.0, qp) / pplus_[i]) : 0.0;
    pminus_[i] = pminus_[i] < 0 ? std::min(1.0, std::min(0.0, qm) / pminus_[i]) : 0.0;
  }
  std::fill(ds_.begin(), ds_.end(), 0.0);
  for (size_t e = 0; e < ne; ++e) {
    const double Aij = anti_[e];
    if (Aij == 0) continue;
    const Index i = dual_.edges[e][0], j = dual_.edges[e][1];
    const double alpha = Aij > 0 ? std::min(pplus_[j], pminus_[i]) : std::min(pplus_[i], pminus_[j]);
    ds_[i] -= alpha * Aij;
    ds_[j] += alpha * Aij;
  }
  for (size_t i = 0; i < np; ++i)
    if (ds_[i] != 0) out[i] += dt * ds_[i] / pore_[i];
}

// One forward-Euler stage from s into out (implicit nodes backward Euler), the water moved.
bool SaturationTransport::stage(const std::vector<double>& s, std::vector<double>& out, double dt,
                                TransportStep& st) {
  const std::vector<double>& flux = *flux_;
  const std::vector<double>& ext = *ext_;
  const size_t np = s.size();
  for (size_t i = 0; i < np; ++i) fw_[i] = fw_curve_(s[i]);
  if (implicit_count_ > 0) {
    std::copy(s.begin(), s.end(), snew_.begin());
    if (!solve_implicit(s, dt, st.implicit_sweeps)) return false;
  }
  std::fill(ds_.begin(), ds_.end(), 0.0);
  for (size_t e = 0; e < flux.size(); ++e) {
    const Index i = dual_.edges[e][0], j = dual_.edges[e][1];
    const double w = flux[e] * fw_[flux[e] >= 0 ? i : j];
    ds_[i] -= w;
    ds_[j] += w;
  }
  double inj = 0, prod = 0;
  for (size_t i = 0; i < np; ++i) {
    double q = inflow_[i];      // water through the inflow boundary
    if (ext[i] > 0) q += ext[i];  // injected at a fixed-pressure node (water)
    inj += q;
    if (ext[i] < 0) {
      const double pw = -ext[i] * fw_[i];  // produced by fractional flow
      q -= pw;
      prod += pw;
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
  if (options_.scheme == TransportScheme::SecondOrder && options_.stepping != TimeStepping::Implicit)
    antidiffuse(s, dt, out);
  st.injected += dt * inj;
  st.produced += dt * prod;
  return true;
}

TransportStep SaturationTransport::advance(std::vector<double>& sw, double dt_max) {
  SBRM_REQUIRE(flux_ != nullptr, "set_flow must come before a transport step");
  const size_t np = sw.size();
  TransportStep st;
  const auto finish = [&](const std::vector<double>& next) {
    for (size_t i = 0; i < np; ++i) {
      st.max_change = std::max(st.max_change, std::abs(next[i] - sw[i]));
      sw[i] = next[i];
    }
  };
  if (options_.stepping == TimeStepping::Implicit) {
    if (!(dt_implicit_ > 0)) {
      const double e = explicit_step(sw);
      dt_implicit_ = std::isfinite(e) ? e : dt_max;
    }
    double dt = std::min(dt_max, dt_implicit_);
    for (int attempt = 0;; ++attempt) {
      TransportStep trial;
      const bool ok = stage(sw, sl_, dt, trial);
      double change = 0;
      for (size_t i = 0; ok && i < np; ++i) change = std::max(change, std::abs(sl_[i] - sw[i]));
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
    for (int attempt = 0;; ++attempt) {
      TransportStep trial;
      if (stage(sw, sl_, dt, trial)) {
        st = trial;
        break;
      }
      if (attempt > 60) throw NotConverged("the implicit saturation update did not converge even at tiny steps");
      dt *= 0.5;
    }
    st.dt = dt;
    finish(sl_);
    return st;
  }
  // Heun (SSP-RK2): s1 = E(s), s2 = E(s1), s_new = (s + s2) / 2. Its second stage must be stable
  // at s1 too: where s1's own explicit step is shorter, the step starts again with that one.
  for (int attempt = 0;; ++attempt) {
    TransportStep a, b;
    bool ok = stage(sw, s1_, dt, a);
    if (ok) {
      const double dt1 = explicit_step(s1_);
      if (dt1 < dt * (1 - 1e-9) && attempt < 60) {
        dt = 0.98 * dt1;
        continue;
      }
      ok = stage(s1_, s2_, dt, b);
    }
    if (!ok) {
      if (attempt > 60) throw NotConverged("the implicit saturation update did not converge even at tiny steps");
      dt *= 0.5;
      continue;
    }
    for (size_t i = 0; i < np; ++i) s2_[i] = 0.5 * (sw[i] + s2_[i]);
    st.injected = 0.5 * (a.injected + b.injected);
    st.produced = 0.5 * (a.produced + b.produced);
    st.implicit_sweeps = a.implicit_sweeps + b.implicit_sweeps;
    st.dt = dt;
    finish(s2_);
    return st;
  }
}

}  // namespace sbrm
