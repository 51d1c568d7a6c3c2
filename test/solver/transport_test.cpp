// The saturation transport (solver/transport.hpp) on structured tet meshes: the observed order of
// the second-order scheme on a smooth advected bump, the local maximum principle and exact water
// balance of every scheme, the implicit equations solved (cycles included), the adaptive choice
// of implicit nodes, and a fast Buckley-Leverett slab through run_impes against Welge's solution.

#include "solver/transport.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "solver/buckley_leverett.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/impes.hpp"
#include "test/solver/box_mesh.hpp"

namespace sbrm {
namespace {

using test::box_mesh;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// f_w = S: a linear fractional flow, saturation advected at the pore velocity.
FractionalFlow linear_flow() {
  return {[](double s) { return s; }, 0.0};
}

// The fluxes of the pressure p = -g . x with unit mobility: F_ij = T_ij (p_i - p_j). P1 CVFEM
// reproduces a linear pressure, so every interior control volume is balanced.
std::vector<double> linear_fluxes(const TetMesh& m, const DualMesh& d, const Vec3& g) {
  Permeability k;
  k.kh.assign(m.tets.size(), 1.0);
  k.kv.assign(m.tets.size(), 1.0);
  const std::vector<double> trans = edge_transmissibility(m, d, k);
  std::vector<double> flux(d.edges.size());
  for (size_t e = 0; e < d.edges.size(); ++e) {
    const Vec3& a = m.points[d.edges[e][0]];
    const Vec3& b = m.points[d.edges[e][1]];
    flux[e] = trans[e] * (-dot(g, a) + dot(g, b));
  }
  return flux;
}

bool on_boundary(const DualMesh& d, Index i) {
  for (const auto& b : d.boundary)
    if (b.node == i) return true;
  return false;
}

// The flow out of the model at each boundary node, as at fixed-pressure nodes (> 0: water
// enters there, < 0: fluid leaves): the net flux leaving the node to its neighbours.
std::vector<double> boundary_ext(const DualMesh& d, const std::vector<double>& flux, size_t np) {
  std::vector<double> out(np, 0.0), ext(np, 0.0);
  for (size_t e = 0; e < d.edges.size(); ++e) {
    out[d.edges[e][0]] += flux[e];
    out[d.edges[e][1]] -= flux[e];
  }
  for (const auto& b : d.boundary) ext[b.node] = out[b.node];
  return ext;
}

// A cos^4 bump of width w centred at c, along x.
double bump(double x, double c, double w) {
  const double u = (x - c) / w;
  return std::abs(u) < 0.5 ? std::pow(std::cos(std::numbers::pi * u), 4) : 0.0;
}

// The L1 error (per unit cross-section) of the advected bump after time t on an n x 1 x 1 slab of
// length 1 (pore velocity 1: porosity 1, unit gradient).
double bump_error(int n, TransportScheme scheme, TimeStepping stepping) {
  const double h = 1.0 / n;
  const TetMesh m = box_mesh(n, 1, 1, h);
  const DualMesh d = build_dual_mesh(m);
  const std::vector<double> flux = linear_fluxes(m, d, {1, 0, 0});
  const std::vector<double> ext(m.points.size(), 0.0), inflow(m.points.size(), 0.0);
  const std::vector<double>& pore = d.cv_volume;
  TransportOptions o;
  o.scheme = scheme;
  o.stepping = stepping;
  o.cfl = 0.5;
  SaturationTransport tr(m, d, pore, inflow, linear_flow(), o);
  tr.set_flow(flux, ext);
  std::vector<double> s(m.points.size());
  const double c0 = 0.3, w = 0.3, t_end = 0.3;
  for (size_t i = 0; i < s.size(); ++i) s[i] = bump(m.points[i].x, c0, w);
  double t = 0;
  while (t < t_end * (1 - 1e-14)) t += tr.advance(s, t_end - t).dt;
  double l1 = 0, area = h * h;
  for (size_t i = 0; i < s.size(); ++i) l1 += pore[i] * std::abs(s[i] - bump(m.points[i].x, c0 + t_end, w));
  return l1 / area;
}

// A broken invariant of the code (a step before the flow is set, fluxes of the wrong size) is a
// bug: sbrm::Error, which commands report as error.kind "internal", never InvalidInput ("the
// model is invalid", a bad-model status in a batch).
TEST(Transport, ABrokenInvariantIsAnInternalErrorNotABadModel) {
  const TetMesh m = box_mesh(4, 1, 1, 0.25);
  const DualMesh d = build_dual_mesh(m);
  const std::vector<double> inflow(m.points.size(), 0.0);
  SaturationTransport tr(m, d, d.cv_volume, inflow, linear_flow(), TransportOptions{});
  std::vector<double> s(m.points.size(), 0.0);
  auto is_internal = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const sbrm::InvalidInput&) {
      return false;
    } catch (const sbrm::Error& e) {
      return std::string(e.what()).find("failed at") != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(is_internal([&] { tr.advance(s, 1.0); }));
  const std::vector<double> short_flux(3, 0.0), ext(m.points.size(), 0.0);
  EXPECT_TRUE(is_internal([&] { tr.set_flow(short_flux, ext); }));
}

TEST(Transport, SecondOrderConvergesAtSecondOrderOnASmoothBump) {
  const double e1 = bump_error(100, TransportScheme::SecondOrder, TimeStepping::Explicit);
  const double e2 = bump_error(200, TransportScheme::SecondOrder, TimeStepping::Explicit);
  const double e3 = bump_error(400, TransportScheme::SecondOrder, TimeStepping::Explicit);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  RecordProperty("l1_100_200_400", std::to_string(e1) + " " + std::to_string(e2) + " " + std::to_string(e3));
  EXPECT_GE(order23, 1.8) << e1 << " " << e2 << " " << e3 << " orders " << order12 << " " << order23;
  EXPECT_GE(order12, 1.6) << e1 << " " << e2 << " " << e3;
  // First order, for contrast: about 1/2 to 1 (the diffusive error of upwinding).
  const double f2 = bump_error(200, TransportScheme::FirstOrder, TimeStepping::Explicit);
  const double f3 = bump_error(400, TransportScheme::FirstOrder, TimeStepping::Explicit);
  EXPECT_LT(std::log2(f2 / f3), 1.1);
  EXPECT_GT(f3, 5 * e3);
}

// One step from a random field on a box with a skewed linear pressure: every interior node stays
// within the range of its own and its neighbours' saturations (no new extrema), every node in
// [S_iw, 1], and the water in place changes by exactly what enters and leaves at the boundary.
void check_one_step(TransportScheme scheme, TimeStepping stepping) {
  const TetMesh m = box_mesh(8, 6, 5, 1.0);
  const DualMesh d = build_dual_mesh(m);
  const std::vector<double> flux = linear_fluxes(m, d, {1.0, 0.6, -0.3});
  const size_t np = m.points.size();
  const std::vector<double> ext = boundary_ext(d, flux, np), inflow(np, 0.0);
  Mobility mob;
  mob.relperm = {0.2, 2.0};
  TransportOptions o;
  o.scheme = scheme;
  o.stepping = stepping;
  SaturationTransport tr(m, d, d.cv_volume, inflow, FractionalFlow::of(mob), o);
  tr.set_flow(flux, ext);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  std::vector<double> s(np);
  for (auto& v : s) v = u(rng);
  const std::vector<double> s0 = s;
  for (int step = 0; step < 3; ++step) {
    const std::vector<double> before = s;
    const TransportStep st = tr.advance(s, 1e9);
    ASSERT_GT(st.dt, 0);
    double change = 0, total = 0;
    for (size_t i = 0; i < np; ++i) {
      change += d.cv_volume[i] * (s[i] - before[i]);
      total += d.cv_volume[i];
      EXPECT_GE(s[i], 0.2 - 1e-15);
      EXPECT_LE(s[i], 1.0 + 1e-15);
      if (on_boundary(d, static_cast<Index>(i))) continue;
      double lo = before[i], hi = before[i];
      for (Index j : d.node_nodes.row(static_cast<Index>(i))) {
        lo = std::min(lo, before[j]);
        hi = std::max(hi, before[j]);
      }
      EXPECT_GE(s[i], lo - 1e-14) << "node " << i << " step " << step;
      EXPECT_LE(s[i], hi + 1e-14) << "node " << i << " step " << step;
    }
    EXPECT_NEAR(change, st.injected - st.produced, 1e-13 * total);
  }
}

TEST(Transport, EverySchemeKeepsTheLocalRangeAndConservesWater) {
  for (auto scheme : {TransportScheme::FirstOrder, TransportScheme::SecondOrder})
    for (auto stepping : {TimeStepping::Explicit, TimeStepping::Adaptive, TimeStepping::Implicit}) {
      SCOPED_TRACE(std::string(to_string(scheme)) + " " + std::string(to_string(stepping)));
      check_one_step(scheme, stepping);
    }
}

// Implicit steps on a flow field with cycles (the wrong-sign edges of a mesh make them): the
// backward-Euler equation of every node, recomputed here from its edges, holds to rounding.
TEST(Transport, ImplicitStepsSolveTheirEquationsAlsoAroundCycles) {
  const TetMesh m = box_mesh(4, 4, 2, 1.0);
  const DualMesh d = build_dual_mesh(m);
  const size_t np = m.points.size(), ne = d.edges.size();
  // The flow of a linear pressure along x, plus a circulation around one face of every fifth
  // tet, ten times stronger than the flow: each such face is a cycle of the upstream graph. A
  // circulation leaves every node balanced.
  std::vector<double> flux = linear_fluxes(m, d, {1e-3, 0, 0});
  double typical = 0;
  for (double f : flux) typical = std::max(typical, std::abs(f));
  const auto edge_of = [&](Index a, Index b) {
    for (size_t e = 0; e < ne; ++e)
      if ((d.edges[e][0] == a && d.edges[e][1] == b) || (d.edges[e][0] == b && d.edges[e][1] == a)) return e;
    return ne;
  };
  for (size_t t = 0; t < m.tets.size(); t += 5) {
    const auto& v = m.tets[t];
    for (auto [a, b] : {std::pair{v[0], v[1]}, std::pair{v[1], v[2]}, std::pair{v[2], v[0]}}) {
      const size_t e = edge_of(a, b);
      flux[e] += (d.edges[e][0] == a ? 1 : -1) * 10 * typical;
    }
  }
  const std::vector<double> ext = boundary_ext(d, flux, np), inflow(np, 0.0);
  Mobility mob;
  mob.relperm = {0.1, 2.0};
  TransportOptions o;
  o.stepping = TimeStepping::Implicit;
  o.max_saturation_change = 0.5;
  const std::vector<double>& pore = d.cv_volume;
  SaturationTransport tr(m, d, pore, inflow, FractionalFlow::of(mob), o);
  tr.set_flow(flux, ext);
  EXPECT_GT(tr.cyclic_blocks(), 0u);
  EXPECT_EQ(tr.implicit_nodes(), np);
  const FractionalFlowCurve f(FractionalFlow::of(mob));
  std::vector<double> s(np, 0.1);
  for (int step = 0; step < 5; ++step) {
    const std::vector<double> old = s;
    const TransportStep st = tr.advance(s, 1e4);
    std::vector<double> r(np, 0.0);
    for (size_t i = 0; i < np; ++i)
      r[i] = pore[i] / st.dt * (s[i] - old[i]) - std::max(0.0, ext[i]) + std::max(0.0, -ext[i]) * f(s[i]);
    for (size_t e = 0; e < ne; ++e) {
      const Index i = d.edges[e][0], j = d.edges[e][1];
      const double w = flux[e] * f(s[flux[e] >= 0 ? i : j]);
      r[i] += w;
      r[j] -= w;
    }
    double worst = 0;
    for (size_t i = 0; i < np; ++i) worst = std::max(worst, std::abs(r[i]));
    EXPECT_LT(worst, 1e-13 * typical) << "step " << step;
    for (double v : s) {
      EXPECT_GE(v, 0.1 - 1e-15);
      EXPECT_LE(v, 1.0 + 1e-15);
    }
  }
}

// Adaptive: the implicit nodes are those whose pore volume / throughput is below the fraction of
// the median, recomputed here; the step is then that of the explicit ones, longer than the
// all-explicit step.
TEST(Transport, AdaptiveMakesTheSmallControlVolumesImplicit) {
  const TetMesh m = box_mesh(10, 4, 4, 1.0);
  const DualMesh d = build_dual_mesh(m);
  const size_t np = m.points.size();
  const std::vector<double> flux = linear_fluxes(m, d, {1, 0, 0});
  const std::vector<double> ext = boundary_ext(d, flux, np), inflow(np, 0.0);
  // A few interior control volumes 100 times smaller, as a mesh's slivers make them.
  std::vector<double> pore = d.cv_volume;
  for (Index i : {Index{69}, Index{137}, Index{205}}) {
    ASSERT_FALSE(on_boundary(d, i));
    pore[i] *= 0.01;
  }
  // Throughput times recomputed here: pore / max(flow leaving, water entering from outside).
  std::vector<double> leave(np, 0.0);
  for (size_t e = 0; e < d.edges.size(); ++e)
    leave[flux[e] >= 0 ? d.edges[e][0] : d.edges[e][1]] += std::abs(flux[e]);
  std::vector<double> tau(np, std::numeric_limits<double>::infinity()), finite;
  for (size_t i = 0; i < np; ++i) {
    const double o = std::max(leave[i] + std::max(0.0, -ext[i]), std::max(0.0, ext[i]));
    if (o > 0) finite.push_back(tau[i] = pore[i] / o);
  }
  std::vector<double> sorted = finite;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  TransportOptions o;
  o.implicit_below = 0.05;
  size_t expect = 0;
  for (double t : tau) expect += t < o.implicit_below * median;
  EXPECT_EQ(expect, 3u);
  Mobility mob;
  SaturationTransport adaptive(m, d, pore, inflow, FractionalFlow::of(mob), o);
  adaptive.set_flow(flux, ext);
  EXPECT_EQ(adaptive.implicit_nodes(), expect);
  EXPECT_DOUBLE_EQ(adaptive.median_throughput_time(), median);
  o.stepping = TimeStepping::Explicit;
  SaturationTransport all_explicit(m, d, pore, inflow, FractionalFlow::of(mob), o);
  all_explicit.set_flow(flux, ext);
  EXPECT_EQ(all_explicit.implicit_nodes(), 0u);
  const std::vector<double> s(np, 0.5);
  EXPECT_GT(adaptive.explicit_step(s), 10 * all_explicit.explicit_step(s));
}

// Buckley-Leverett on a ~300-node slab (75 x 1 x 1 cubes of 1 m) through the whole IMPES loop:
// water balance, S_w bounds, and the front where Welge puts it. A conservative monotone scheme
// smears the shock over a few cells around its exact place (the balance fixes where it is), so
// the a-priori bound of the front position is 3 cells.
struct SlabRun {
  FlowResult result;
  double front_m = 0, welge_front_m = 0, l1_m = 0;
};

SlabRun buckley_leverett_slab(TransportScheme scheme, TimeStepping stepping) {
  const int n = 75;
  const TetMesh m = box_mesh(n, 1, 1, 1.0);
  const DualMesh d = build_dual_mesh(m);
  const size_t np = m.points.size();
  FlowProblem pb;
  pb.k.kh.assign(m.tets.size(), 1e-12);
  pb.k.kv.assign(m.tets.size(), 1e-12);
  pb.porosity.assign(m.tets.size(), 0.2);
  pb.dirichlet.assign(np, kNaN);
  pb.inflow.assign(np, 0.0);
  const double u = 1e-5;            // m/s
  for (const auto& b : d.boundary)  // the face x = 0 (an area's x part lies on the planes x = const)
    if (m.points[b.node].x < 1e-9) pb.inflow[b.node] += u * std::max(0.0, -b.area.x);
  for (size_t i = 0; i < np; ++i)
    if (m.points[i].x > n - 1e-9) pb.dirichlet[i] = 0;
  pb.relperm = {0.0, 2.0};
  pb.initial_sw = 0;
  pb.end_time = 5e5;
  pb.outputs = 1;
  pb.transport.scheme = scheme;
  pb.transport.stepping = stepping;
  SlabRun run;
  run.result = run_impes(m, d, pb);
  BuckleyLeverettCase c;
  c.krw = [&](double s) { return pb.relperm.krw(s); };
  c.kro = [&](double s) { return pb.relperm.kro(s); };
  c.velocity = u;
  c.porosity = 0.2;
  const BuckleyLeverett bl(c);
  run.welge_front_m = bl.front_position(pb.end_time);
  // The numerical front: where the cross-section mean of S_w first falls below half the front
  // saturation, interpolated between the node columns.
  std::vector<double> col(n + 1, 0.0), cnt(n + 1, 0.0);
  for (size_t i = 0; i < np; ++i) {
    const int k = static_cast<int>(std::lround(m.points[i].x));
    col[k] += run.result.sw[i];
    cnt[k] += 1;
    run.l1_m += d.cv_volume[i] * std::abs(run.result.sw[i] - bl.saturation(m.points[i].x, pb.end_time));
  }
  const double half = 0.5 * bl.front_saturation();
  for (int k = 0; k < n; ++k) {
    const double a = col[k] / cnt[k], b = col[k + 1] / cnt[k + 1];
    if (a >= half && b < half) {
      run.front_m = k + (a - half) / (a - b);
      break;
    }
  }
  return run;
}

TEST(Transport, BuckleyLeverettSlabMatchesWelge) {
  for (auto [scheme, stepping] : {std::pair{TransportScheme::SecondOrder, TimeStepping::Adaptive},
                                  std::pair{TransportScheme::SecondOrder, TimeStepping::Explicit},
                                  std::pair{TransportScheme::FirstOrder, TimeStepping::Explicit}}) {
    SCOPED_TRACE(std::string(to_string(scheme)) + " " + std::string(to_string(stepping)));
    const SlabRun r = buckley_leverett_slab(scheme, stepping);
    EXPECT_LE(r.result.mass_balance_rel, 1e-12);
    EXPECT_GE(r.result.sw_min, 0.0 - 1e-15);
    EXPECT_LE(r.result.sw_max, 1.0 + 1e-15);
    EXPECT_NEAR(r.front_m, r.welge_front_m, 3.0) << "L1 " << r.l1_m;
    RecordProperty(std::string(to_string(scheme)) + "_" + std::string(to_string(stepping)),
                   "L1 " + std::to_string(r.l1_m) + " m, front " + std::to_string(r.front_m) + " m (Welge " +
                       std::to_string(r.welge_front_m) + " m)");
    EXPECT_NEAR(r.result.injected, 1e-5 * 1.0 * 5e5, 1e-9 * 5.0);
  }
  // The second-order scheme is the sharper one: closer to Welge in L1 and at the front.
  const SlabRun second = buckley_leverett_slab(TransportScheme::SecondOrder, TimeStepping::Explicit);
  const SlabRun first = buckley_leverett_slab(TransportScheme::FirstOrder, TimeStepping::Explicit);
  EXPECT_LT(second.l1_m, first.l1_m);
  EXPECT_LT(std::abs(second.front_m - second.welge_front_m), std::abs(first.front_m - first.welge_front_m));
}

}  // namespace
}  // namespace sbrm
