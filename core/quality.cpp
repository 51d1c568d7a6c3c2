#include "core/quality.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <thread>

namespace sbrm {

double TetQuality::min_dihedral_deg() const {
  return *std::min_element(dihedral_deg.begin(), dihedral_deg.end());
}
double TetQuality::max_dihedral_deg() const {
  return *std::max_element(dihedral_deg.begin(), dihedral_deg.end());
}

TetQuality tet_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TetQuality q;
  const Vec3 p[4] = {a, b, c, d};
  q.volume = tet_volume(a, b, c, d);
  static constexpr int E[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  double lmax = 0, lmin = INFINITY;
  for (const auto& e : E) {
    const double l = distance(p[e[0]], p[e[1]]);
    lmax = std::max(lmax, l);
    lmin = std::min(lmin, l);
  }
  // Face k is opposite vertex k; its outward normal (area-weighted).
  static constexpr int F[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  Vec3 n[4];
  double amax = 0;
  for (int k = 0; k < 4; ++k) {
    n[k] = 0.5 * cross(p[F[k][1]] - p[F[k][0]], p[F[k][2]] - p[F[k][0]]);
    if (q.volume < 0) n[k] = -n[k];
    amax = std::max(amax, norm(n[k]));
  }
  const double vol = std::abs(q.volume);
  q.aspect_ratio = vol > 0 ? lmax * amax / (3 * vol) : INFINITY;
  // Circumradius: |alpha| / (12 V) with alpha the classical formula on the edge vectors from a.
  const Vec3 u = b - a, v = c - a, w = d - a;
  const Vec3 num = dot(u, u) * cross(v, w) + dot(v, v) * cross(w, u) + dot(w, w) * cross(u, v);
  const double R = vol > 0 ? norm(num) / (12 * vol) : INFINITY;
  q.radius_edge = lmin > 0 ? R / lmin : INFINITY;
  // Dihedral angle at edge (i, j): between the two faces containing it, the ones opposite the
  // other two vertices k and l: pi - angle(n_k, n_l).
  for (int e = 0; e < 6; ++e) {
    int kl[2], m = 0;
    for (int x = 0; x < 4; ++x)
      if (x != E[e][0] && x != E[e][1]) kl[m++] = x;
    const Vec3 &nk = n[kl[0]], &nl = n[kl[1]];
    const double den = norm(nk) * norm(nl);
    const double cosang = den > 0 ? std::clamp(dot(nk, nl) / den, -1.0, 1.0) : 1.0;
    q.dihedral_deg[e] = 180.0 - std::acos(cosang) * 180.0 / std::numbers::pi;
  }
  return q;
}

MeshQuality measure_quality(const TetMesh& m) {
  MeshQuality mq;
  const size_t nt = m.tets.size();
  mq.tets.resize(nt);
  // Per-tet measures in parallel (independent), then the summaries in one pass.
  const size_t nthreads = std::clamp<size_t>(std::thread::hardware_concurrency(), 1, 8);
  {
    // jthreads: if starting one fails (EAGAIN under a memory limit), the started ones are joined
    // while the exception leaves, instead of std::terminate() on a joinable std::thread.
    std::vector<std::jthread> pool;
    for (size_t w = 0; w < nthreads; ++w)
      pool.emplace_back([&, w] {
        for (size_t t = nt * w / nthreads; t < nt * (w + 1) / nthreads; ++t) {
          const auto& v = m.tets[t];
          mq.tets[t] = tet_quality(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]);
        }
      });
    for (auto& th : pool) th.join();
  }
  std::vector<double> ar, dih, re;
  ar.reserve(nt);
  re.reserve(nt);
  dih.reserve(6 * nt);
  mq.volume_min = nt == 0 ? 0 : INFINITY;
  size_t above6 = 0;
  double sum_ar = 0;
  mq.regions.resize(m.region_names.size());
  for (size_t r = 0; r < mq.regions.size(); ++r)
    mq.regions[r] = {static_cast<int>(r), m.region_names[r], 0, 0};
  for (size_t t = 0; t < nt; ++t) {
    const TetQuality& q = mq.tets[t];
    mq.aspect_max = std::max(mq.aspect_max, q.aspect_ratio);
    sum_ar += q.aspect_ratio;
    above6 += q.aspect_ratio > 6;
    mq.dihedral_min = std::min(mq.dihedral_min, q.min_dihedral_deg());
    mq.dihedral_max = std::max(mq.dihedral_max, q.max_dihedral_deg());
    mq.radius_edge_max = std::max(mq.radius_edge_max, q.radius_edge);
    mq.volume_min = std::min(mq.volume_min, q.volume);
    mq.volume_total += q.volume;
    ar.push_back(q.aspect_ratio);
    re.push_back(q.radius_edge);
    dih.insert(dih.end(), q.dihedral_deg.begin(), q.dihedral_deg.end());
    const int r = m.tet_region[t];
    if (r >= 0 && r < static_cast<int>(mq.regions.size())) {
      ++mq.regions[r].tets;
      mq.regions[r].volume += q.volume;
    }
  }
  if (nt > 0) {
    mq.aspect_mean = sum_ar / nt;
    mq.fraction_aspect_above_6 = static_cast<double>(above6) / nt;
  }
  // Histograms as in the paper's figure 8: aspect ratio 1..11 (last bin open), dihedral 0..180.
  mq.aspect_hist = make_histogram(ar, linear_edges(1.0, 11.0, 40));
  mq.dihedral_hist = make_histogram(dih, linear_edges(0.0, 180.0, 36));
  mq.radius_edge_hist = make_histogram(re, linear_edges(0.5, 3.0, 25));
  return mq;
}

}  // namespace sbrm
