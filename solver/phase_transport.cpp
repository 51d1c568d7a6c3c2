#include "solver/phase_transport.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "core/error.hpp"

namespace sbrm {

double PhaseProperties::pc(double sw) const {
  if (!(pc_entry > 0)) return 0.0;
  const double se = mobility.relperm.effective(sw);
  if (!(se > 0)) return pc_max;
  return std::min(pc_max, pc_entry * std::pow(se, -1.0 / mobility.relperm.lambda));
}

PhaseTransport::PhaseTransport(const TetMesh& mesh, const DualMesh& dual, const std::vector<double>& trans,
                               const std::vector<double>& pore, const std::vector<double>& inflow,
                               const PhaseProperties& phases, double cfl)
    : mesh_(mesh), dual_(dual), trans_(trans), pore_(pore), inflow_(inflow), ph_(phases), cfl_(cfl) {
  const size_t np = pore.size();
  for (auto* v : {&ds_, &next_, &produced_, &pw_, &deriv_, &delta_}) v->assign(np, 0.0);
}

void PhaseTransport::set_flow(const std::vector<double>& flux, const std::vector<double>& ext) {
  SBRM_CHECK(flux.size() == dual_.edges.size() && ext.size() == pore_.size(),
             "fluxes per edge and per node are needed");
  flux_ = &flux;
  ext_ = &ext;
  // The total flux of an iterative or a direct solve balances each control volume only to its
  // rounding (and the solver's tolerance): delta_i = out - in - inflow - ext. Left alone, a control
  // volume full of water (f_w = 1) would gain delta_i of water per second and creep past S_w = 1.
  // The transport adds f_w(S_i) delta_i back: where all is water that cancels exactly; elsewhere it
  // is a rounding-sized source, which the water balance of the run measures.
  std::fill(delta_.begin(), delta_.end(), 0.0);
  for (size_t e = 0; e < dual_.edges.size(); ++e) {
    delta_[dual_.edges[e][0]] += flux[e];
    delta_[dual_.edges[e][1]] -= flux[e];
  }
  for (size_t i = 0; i < delta_.size(); ++i) delta_[i] -= inflow_[i] + ext[i];
}

double PhaseTransport::water_flux(double F, double T, double si, double sj, double zi, double zj) const {
  const Mobility& m = ph_.mobility;
  // H = T G: the flux that gravity and capillarity drive water i -> j relative to oil.
  double H = T * ((ph_.gw() - ph_.go()) * (zi - zj) - (ph_.pc(si) - ph_.pc(sj)));
  const bool flip = F < 0;  // the mirror image: F >= 0 below
  if (flip) {
    F = -F;
    H = -H;
    std::swap(si, sj);
  }
  double lw = 0, lo = 0;
  if (H >= 0) {  // water flows i -> j; oil too where F outweighs the counter-flow
    lw = m.water(si);
    lo = F - lw * H >= 0 ? m.oil(si) : m.oil(sj);
  } else {  // oil flows i -> j; water where F outweighs
    lo = m.oil(si);
    lw = F + lo * H >= 0 ? m.water(si) : m.water(sj);
  }
  const double t = lw + lo;
  const double fw = t > 0 ? lw / t * (F + lo * H) : 0.0;
  return flip ? -fw : fw;
}

void PhaseTransport::rates(const std::vector<double>& s, std::vector<double>& ds, double& inj, double& prod) {
  const std::vector<double>& F = *flux_;
  const std::vector<double>& ext = *ext_;
  std::fill(ds.begin(), ds.end(), 0.0);
  for (size_t e = 0; e < dual_.edges.size(); ++e) {
    const Index i = dual_.edges[e][0], j = dual_.edges[e][1];
    const double w = water_flux(F[e], trans_[e], s[i], s[j], mesh_.points[i].z, mesh_.points[j].z);
    ds[i] -= w;
    ds[j] += w;
  }
  inj = prod = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const double q = inflow_[i] + std::max(0.0, ext[i]);  // water in through the boundary, a well
    pw_[i] = ext[i] < 0 ? -ext[i] * ph_.mobility.fw(s[i]) : 0.0;
    const double c = ph_.mobility.fw(s[i]) * delta_[i];  // the imbalance's water (set_flow), counted
    ds[i] += q - pw_[i] + c;
    inj += q + std::max(0.0, c);
    pw_[i] += std::max(0.0, -c);
    prod += pw_[i];
  }
}

TransportStep PhaseTransport::advance(std::vector<double>& sw, double dt_max) {
  SBRM_CHECK(flux_ != nullptr, "set_flow must come before a transport step");
  const std::vector<double>& F = *flux_;
  const std::vector<double>& ext = *ext_;
  const size_t np = sw.size();
  const double swi = ph_.mobility.relperm.swi;
  // The stable step: pore_i / sum |dF_w / dS_i| over the faces and the production.
  std::fill(deriv_.begin(), deriv_.end(), 0.0);
  constexpr double h = 1e-6;
  auto shifted = [&](double s) { return s + h <= 1 ? s + h : s - h; };
  for (size_t e = 0; e < dual_.edges.size(); ++e) {
    const Index i = dual_.edges[e][0], j = dual_.edges[e][1];
    const double zi = mesh_.points[i].z, zj = mesh_.points[j].z;
    const double si = sw[i], sj = sw[j], si1 = shifted(si), sj1 = shifted(sj);
    const double w0 = water_flux(F[e], trans_[e], si, sj, zi, zj);
    deriv_[i] += std::abs(water_flux(F[e], trans_[e], si1, sj, zi, zj) - w0) / std::abs(si1 - si);
    deriv_[j] += std::abs(water_flux(F[e], trans_[e], si, sj1, zi, zj) - w0) / std::abs(sj1 - sj);
  }
  double dt = dt_max;
  for (size_t i = 0; i < np; ++i) {
    if (ext[i] < 0) deriv_[i] += -ext[i] * std::abs(ph_.mobility.dfw(sw[i]));
    if (deriv_[i] > 0 && pore_[i] > 0) dt = std::min(dt, cfl_ * pore_[i] / deriv_[i]);
  }
  SBRM_REQUIRE(std::isfinite(dt) && dt > 0, "the explicit step is not finite: no flow and no time limit");
  TransportStep st;
  double inj = 0, prod = 0;
  rates(sw, ds_, inj, prod);
  for (int attempt = 0;; ++attempt) {
    bool ok = true;
    for (size_t i = 0; i < np; ++i) {
      next_[i] = pore_[i] > 0 ? sw[i] + dt * ds_[i] / pore_[i] : sw[i];
      ok = ok && next_[i] >= swi - 1e-12 && next_[i] <= 1 + 1e-12;
    }
    if (ok) break;
    if (attempt > 50) throw NotConverged("the explicit gravity-capillary saturation step left [S_iw, 1]");
    dt *= 0.5;
  }
  for (size_t i = 0; i < np; ++i) {
    st.max_change = std::max(st.max_change, std::abs(next_[i] - sw[i]));
    sw[i] = next_[i];
    produced_[i] = dt * pw_[i];
  }
  st.dt = dt;
  st.injected = dt * inj;
  st.produced = dt * prod;
  return st;
}

}  // namespace sbrm
