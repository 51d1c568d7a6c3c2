// Peaceman wells, their controls, and gravity and capillary pressure, checked against analytic
// values: Peaceman's equivalent radius, the radial pressure drop of a line source, the
// capillary-gravity equilibrium of a closed column, and the water balance with everything on.

#include "solver/wells.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/impes.hpp"
#include "test/solver/box_mesh.hpp"

namespace sbrm {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMd = 9.869233e-16;

struct Box {
  TetMesh mesh;
  DualMesh dual;
  int nx, ny, nz;
  double h;
  Box(int nx_, int ny_, int nz_, double h_)
      : mesh(test::box_mesh(nx_, ny_, nz_, h_)),
        dual(build_dual_mesh(mesh)),
        nx(nx_),
        ny(ny_),
        nz(nz_),
        h(h_) {}
  Index id(int i, int j, int k) const { return static_cast<Index>(i + (nx + 1) * (j + (ny + 1) * k)); }
};

Permeability uniform(const TetMesh& m, double kh, double kv) {
  Permeability k;
  k.kh.assign(m.tets.size(), kh);
  k.kv.assign(m.tets.size(), kv);
  return k;
}

FlowProblem problem(const TetMesh& m, const Permeability& k) {
  FlowProblem pb;
  pb.k = k;
  pb.porosity.assign(m.tets.size(), 0.2);
  pb.dirichlet.assign(m.points.size(), kNaN);
  pb.inflow.assign(m.points.size(), 0.0);
  pb.relperm = {0.0, 2.0};
  pb.end_time = 1.0;
  return pb;
}

// On the Kuhn mesh of cubes the P1 stiffness of the Laplacian is the 7-point stencil, so a
// vertical well node sees the 5-point stencil in its plane: Peaceman's argument gives
// r_o = exp(-pi/2) h = 0.2079 h, his numerical value is 0.1985 h (within the argument's 5%).
TEST(PeacemanIndex, VerticalWellOnAStructuredMeshHasPeacemansRadius) {
  const Box b(20, 20, 4, 2.0);
  const double kh = 100 * kMd;
  const Permeability k = uniform(b.mesh, kh, 0.1 * kh);
  FlowWell w;
  w.name = "W";
  for (int kz = 0; kz <= b.nz; ++kz) w.nodes.push_back(b.id(10, 10, kz));
  w.radius = 0.1;
  peaceman_index(b.mesh, b.dual, k, edge_transmissibility(b.mesh, b.dual, k), w);
  for (size_t s = 0; s < w.nodes.size(); ++s) {
    EXPECT_NEAR(w.r_o[s], std::exp(-std::numbers::pi / 2) * b.h, 1e-9 * b.h) << "node " << s;
    EXPECT_LT(std::abs(w.r_o[s] / (0.1985 * b.h) - 1), 0.05);
    const double L = (s == 0 || s + 1 == w.nodes.size() ? 0.5 : 1.0) * b.h;
    EXPECT_NEAR(w.length[s], L, 1e-12);
    EXPECT_NEAR(w.index[s], 2 * std::numbers::pi * kh * L / std::log(w.r_o[s] / w.radius), 1e-9 * w.index[s]);
  }
}

// A well that ends inside the mesh, and nodes just beyond its ends, nearly on its axis (0.01 h
// off it, as unstructured meshes have them): they see the tip, not the line source, and must not
// enter the radial sum (with them, ln r_j -> -inf drove r_o to 1e-5 m on the Buckley-Leverett case
// of the OPM comparison). Moving them by 0.01 h changes no r_o by more than 10%.
TEST(PeacemanIndex, NodesBeyondAWellsEndDoNotEnterItsRadius) {
  auto radii = [](bool perturb) {
    Box b(12, 12, 8, 1.0);
    if (perturb) {
      b.mesh.points[b.id(6, 6, 7)].x += 0.01;  // just beyond the top end, nearly on the axis
      b.mesh.points[b.id(6, 6, 1)].y += 0.01;  // just beyond the bottom end
      b.dual = build_dual_mesh(b.mesh);
    }
    const Permeability k = uniform(b.mesh, 100 * kMd, 100 * kMd);
    FlowWell w;
    w.name = "W";
    for (int kz = 2; kz <= 6; ++kz) w.nodes.push_back(b.id(6, 6, kz));
    peaceman_index(b.mesh, b.dual, k, edge_transmissibility(b.mesh, b.dual, k), w);
    return w.r_o;
  };
  const std::vector<double> a = radii(false), b = radii(true);
  for (size_t s = 0; s < a.size(); ++s) {
    EXPECT_LT(std::abs(std::log(b[s] / a[s])), std::log(1.1))
        << "node " << s << ": " << a[s] << " -> " << b[s];
    EXPECT_GT(a[s], 0.1);  // of h: finite, of the order of Peaceman's 0.2 h (the ends: exp(-pi/4) h)
  }
}

// A horizontal well along x in an anisotropic medium (k_z = k_h / 10): Peaceman's (1983)
// anisotropic equivalent radius 0.28 [(kz/ky)^(1/2) dy^2 + (ky/kz)^(1/2) dz^2]^(1/2) /
// [(kz/ky)^(1/4) + (ky/kz)^(1/4)], within the argument's accuracy.
TEST(PeacemanIndex, HorizontalWellInAnAnisotropicMediumHasPeacemansRadius) {
  const Box b(6, 20, 20, 1.0);
  const double kh = 100 * kMd, kv = 10 * kMd;
  const Permeability k = uniform(b.mesh, kh, kv);
  FlowWell w;
  w.name = "H";
  for (int i = 0; i <= b.nx; ++i) w.nodes.push_back(b.id(i, 10, 10));
  peaceman_index(b.mesh, b.dual, k, edge_transmissibility(b.mesh, b.dual, k), w);
  const double ky = kh, kz = kv, dy = b.h, dz = b.h;
  const double peaceman = 0.28 * std::sqrt(std::sqrt(kz / ky) * dy * dy + std::sqrt(ky / kz) * dz * dz) /
                          (std::pow(kz / ky, 0.25) + std::pow(ky / kz, 0.25));
  for (size_t s = 0; s < w.nodes.size(); ++s) EXPECT_LT(std::abs(w.r_o[s] / peaceman - 1), 0.05) << w.r_o[s];
}

// A single well at a fixed rate in a large homogeneous box, the nodes beyond radius R held at the
// analytic line-source pressure p(r) = P - q mu / (2 pi k H) ln(r / r_w) (an infinite-acting
// steady state): the computed bottom-hole pressure is P, to the accuracy of r_o (5% in r_o is
// 0.05 of the unit q mu / (2 pi k H), 1% of the drop ln(R / r_w) = 4.9 units).
TEST(PeacemanWell, FixedRateWellHasTheAnalyticRadialPressureDrop) {
  const Box b(30, 30, 2, 1.0);
  const double kh = 200 * kMd, mu = 1e-3, H = 2.0, rw = 0.1, q = 20.0 / 86400, P = 200e5;
  FlowProblem pb = problem(b.mesh, uniform(b.mesh, kh, kh));
  pb.mu_o = pb.mu_w = mu;
  pb.fixed_pressure = true;
  pb.outputs = 1;
  const Vec3 c{15, 15, 0};
  const double unit = q * mu / (2 * std::numbers::pi * kh * H);
  for (size_t i = 0; i < b.mesh.points.size(); ++i) {
    const double r = std::hypot(b.mesh.points[i].x - c.x, b.mesh.points[i].y - c.y);
    if (r >= 12) pb.dirichlet[i] = P - unit * std::log(r / rw);
  }
  FlowWell w;
  w.name = "I";
  w.injector = true;
  w.rate = q;
  w.surface_rate = false;
  w.radius = rw;
  for (int kz = 0; kz <= b.nz; ++kz) w.nodes.push_back(b.id(15, 15, kz));
  pb.wells.push_back(w);
  pb.initial_sw = 1.0;  // water everywhere: lambda_t = 1 / mu whatever flows
  pb.relperm = {0.0, 2.0};
  pb.end_time = 10;
  const FlowResult r = run_impes(b.mesh, b.dual, pb);
  ASSERT_EQ(r.production.size(), 1u);
  const WellReport& x = r.production[0].wells[0];
  EXPECT_EQ(x.control, WellControl::Rate);
  EXPECT_NEAR(x.injection_rate, q, 1e-9 * q);
  const double drop_analytic = unit * std::log(12 / rw);
  std::printf("BHP - analytic %.4g Pa, %.3g of the drop %.4g Pa\n", x.bhp - P, (x.bhp - P) / drop_analytic,
              drop_analytic);
  EXPECT_LT(std::abs(x.bhp - P), 0.02 * drop_analytic) << "BHP " << x.bhp << " analytic " << P;
}

// A closed column with gravity and Brooks-Corey capillary pressure, started uniform: at
// equilibrium both phase potentials are constant, so p_c(S(z)) = C + (rho_w - rho_o) g z, C
// set by the water in place. The profile is recomputed by bisection on C.
TEST(GravityCapillarity, ClosedColumnReachesTheAnalyticEquilibrium) {
  const Box b(1, 1, 20, 0.5);
  FlowProblem pb = problem(b.mesh, uniform(b.mesh, 1000 * kMd, 1000 * kMd));
  pb.relperm = {0.1, 2.0};
  pb.initial_sw = 0.64;
  pb.gravity = true;
  pb.rho_w = 1000;
  pb.rho_o = 800;
  pb.pc_entry = 0.3e5;
  pb.pc_max = 3e5;
  pb.end_time = 1e8;  // at 2e7 s the largest difference is still 0.020
  pb.outputs = 1;
  const FlowResult r = run_impes(b.mesh, b.dual, pb);
  EXPECT_TRUE(r.phase_upwinding);
  // Closed: nothing enters, nothing leaves, but the rounding of the total flux that the transport
  // takes out at each node's f_w (phase_transport.hpp), counted as injected and produced.
  double in_place = 0;
  for (size_t i = 0; i < b.mesh.points.size(); ++i) in_place += b.dual.cv_volume[i] * 0.2 * 0.64;
  EXPECT_LT(r.injected, 1e-10 * in_place);  // measured 4e-12 m^3 of 0.32 m^3 over 39k steps
  EXPECT_LT(r.produced, 1e-10 * in_place);
  EXPECT_LE(r.mass_balance_rel, 1e-12);
  EXPECT_GE(r.sw_min, 0.1 - 1e-12);
  EXPECT_LE(r.sw_max, 1 + 1e-12);
  // The analytic profile: S(z) from p_c = C + drho g z, C such that the water in place is kept.
  std::vector<double> pore(b.mesh.points.size(), 0.0);
  for (size_t t = 0; t < b.mesh.tets.size(); ++t) {
    const auto& v = b.mesh.tets[t];
    const double vol =
        tet_volume(b.mesh.points[v[0]], b.mesh.points[v[1]], b.mesh.points[v[2]], b.mesh.points[v[3]]);
    for (Index n : v) pore[n] += 0.25 * 0.2 * vol;
  }
  const double drho_g = 200 * pb.g;
  auto s_of = [&](double C, double z) {
    const double pc = C + drho_g * z;
    const double se = pc <= pb.pc_entry ? 1.0 : std::pow(pb.pc_entry / pc, pb.relperm.lambda);
    return 0.1 + 0.9 * se;
  };
  double water = 0;
  for (size_t i = 0; i < pore.size(); ++i) water += pore[i] * 0.64;
  double lo = 0, hi = 1e6;
  for (int it = 0; it < 200; ++it) {
    const double C = 0.5 * (lo + hi);
    double w = 0;
    for (size_t i = 0; i < pore.size(); ++i) w += pore[i] * s_of(C, b.mesh.points[i].z);
    (w > water ? lo : hi) = C;
  }
  double worst = 0;
  for (size_t i = 0; i < pore.size(); ++i)
    worst = std::max(worst, std::abs(r.sw[i] - s_of(lo, b.mesh.points[i].z)));
  std::printf("largest |S_w - S_w equilibrium| %.3g after %zu steps\n", worst, r.steps);
  EXPECT_LT(worst, 0.01);
  // Out of equilibrium at the start: the profile moved by much more than the bound.
  EXPECT_GT(std::abs(s_of(lo, 0.0) - 0.64), 0.2);
}

// Everything on at once: a rate injector whose maximum pressure is reached (it switches to
// pressure control), a producer at a liquid rate with a minimum pressure, gravity and capillary
// pressure: water is conserved to 1e-12 and S_w stays in [S_iw, 1].
TEST(PeacemanWell, BalanceHoldsWithSwitchesGravityAndCapillarity) {
  const Box b(10, 10, 4, 2.0);
  FlowProblem pb = problem(b.mesh, uniform(b.mesh, 50 * kMd, 5 * kMd));
  pb.relperm = {0.2, 2.0};
  pb.initial_sw = 0.2;
  pb.gravity = true;
  pb.pc_entry = 0.05e5;
  pb.pc_max = 0.5e5;
  pb.end_time = 200 * 86400.0;
  pb.outputs = 20;
  FlowWell inj, prod;
  inj.name = "I";
  inj.injector = true;
  inj.rate = 50.0 / 86400;
  inj.pressure = 150e5;  // reached: the injector switches to it
  prod.name = "P";
  prod.rate = 40.0 / 86400;
  prod.pressure = 100e5;
  for (int kz = 0; kz <= b.nz; ++kz) {
    inj.nodes.push_back(b.id(1, 1, kz));
    prod.nodes.push_back(b.id(9, 9, kz));
  }
  pb.wells = {inj, prod};
  const FlowResult r = run_impes(b.mesh, b.dual, pb);
  std::printf("mass balance %.3g over %zu steps, %zu control switches\n", r.mass_balance_rel, r.steps,
              r.well_events.size());
  EXPECT_LE(r.mass_balance_rel, 1e-12);
  EXPECT_GE(r.sw_min, 0.2 - 1e-12);
  EXPECT_LE(r.sw_max, 1 + 1e-12);
  const bool injector_switched =
      std::any_of(r.well_events.begin(), r.well_events.end(), [](const WellEvent& e) {
        return e.well == "I" && e.from == WellControl::Rate && e.to == WellControl::Pressure;
      });
  EXPECT_TRUE(injector_switched);
  // The injector's BHP is then its limit, and the cumulative volumes add up to the field's.
  const ProductionReport& last = r.production.back();
  EXPECT_DOUBLE_EQ(last.wells[0].bhp, 150e5);
  EXPECT_NEAR(last.wells[0].cum_injected, last.field.cum_injected, 1e-9 * last.field.cum_injected);
  EXPECT_NEAR(last.field.cum_injected, r.injected, 1e-9 * r.injected);
  EXPECT_NEAR(last.wells[1].cum_water, r.produced, 1e-9 * r.injected);
}

}  // namespace
}  // namespace sbrm
