// The mesh improvement stage: flips and smoothing decided with exact orientation predicates
// (meshing/exact_predicates.hpp). See mesh_improve.hpp for what is kept exactly.

#include "meshing/mesh_improve.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "meshing/exact_predicates.hpp"

namespace sbrm {

namespace {

// improve_quality squared, with its sign: the same order, without the square roots.
double quality2(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 ab = b - a, ac = c - a, ad = d - a;
  const double six_v = dot(cross(ab, ac), ad);
  if (!(six_v > 0)) return six_v < 0 ? -1.0 : 0.0;
  const Vec3 bc = c - b, bd = d - b, cd = d - c;
  const double lmax2 =
      std::max({dot(ab, ab), dot(ac, ac), dot(ad, ad), dot(bc, bc), dot(bd, bd), dot(cd, cd)});
  const Vec3 n0 = cross(bc, bd), n1 = cross(ac, ad), n2 = cross(ab, ad), n3 = cross(ab, ac);
  const double a2max = std::max({dot(n0, n0), dot(n1, n1), dot(n2, n2), dot(n3, n3)});
  return six_v * six_v / (a2max * lmax2);
}

}  // namespace

// Twice the face areas; the smallest height is 3 V / (largest face area) = six_v / (2 A)max, so
// quality2 = (hmin / lmax)^2 with the sign of the volume.
double improve_quality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double q2 = quality2(a, b, c, d);
  return q2 > 0 ? std::sqrt(q2) : q2;
}

namespace {

// The cosine of the tet's smallest dihedral angle (the largest of the six cosines).
double smallest_angle_cos(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  // Outward normals of the faces opposite a, b, c, d (for a positive tet): n0, -n1, n2, -n3; the
  // angle at the edge between faces k and l has cos = -(o_k . o_l) / (|o_k| |o_l|).
  const Vec3 n0 = cross(c - b, d - b), n1 = cross(c - a, d - a), n2 = cross(b - a, d - a),
             n3 = cross(b - a, c - a);
  const double s0 = dot(n0, n0), s1 = dot(n1, n1), s2 = dot(n2, n2), s3 = dot(n3, n3);
  if (!(s0 > 0 && s1 > 0 && s2 > 0 && s3 > 0)) return 1.0;
  return std::max({dot(n0, n1) / std::sqrt(s0 * s1), -dot(n0, n2) / std::sqrt(s0 * s2),
                   dot(n0, n3) / std::sqrt(s0 * s3), dot(n1, n2) / std::sqrt(s1 * s2),
                   -dot(n1, n3) / std::sqrt(s1 * s3), dot(n2, n3) / std::sqrt(s2 * s3)});
}

// No operation makes a dihedral angle below 5 degrees (the sliver bound the reports count), or
// below the smallest one it replaces.
constexpr double kCos5 = 0.9961946980917455;

using Tet = std::array<Index, 4>;
using Clock = std::chrono::steady_clock;
// A fixed-capacity list for the local operations (no allocation in the inner loops).
template <class T, size_t N>
struct Small {
  std::array<T, N> v;
  size_t n = 0;
  bool push(const T& x) {
    if (n == N) return false;
    v[n++] = x;
    return true;
  }
  const T* begin() const { return v.data(); }
  const T* end() const { return v.data() + n; }
  T& operator[](size_t i) { return v[i]; }
  const T& operator[](size_t i) const { return v[i]; }
  size_t size() const { return n; }
};

// Smallest gains taken (of the squared quality): below them a pass would creep for ever.
constexpr double kSmoothGain = 1.02, kFlipGain = 1.001;
constexpr int kSmoothIterations = 3;  // steepest-ascent steps per vertex and pass
constexpr RegionId kDead = std::numeric_limits<RegionId>::min();

std::array<Index, 3> sorted3(Index a, Index b, Index c) {
  std::array<Index, 3> k{a, b, c};
  std::sort(k.begin(), k.end());
  return k;
}

enum class PointClass : char { Fixed, Facet, Free };

class Improver {
 public:
  Improver(TetMesh& mesh, const std::vector<char>& fixed, const ImproveOptions& o)
      : m_(mesh),
        o_(o),
        inc_(mesh.points.size()),
        tried_(mesh.tets.size(), 0),
        dirty_(mesh.points.size(), 1),
        stamp_(mesh.tets.size(), 0) {
    for (Index t = 0; t < static_cast<Index>(m_.tets.size()); ++t)
      for (Index v : m_.tets[t]) inc_[v].push_back(t);
    init_control_volumes();
    constrain_faces();
    classify_points(fixed);
  }

  ImproveStats run() {
    ImproveStats s;
    s.tets_before = m_.tets.size();
    const double q_work = 1.0 / (o_.aspect_work * o_.aspect_work);  // squared, as q()
    for (s.passes = 0; s.passes < o_.max_passes;) {
      ++s.passes;
      size_t changes = 0;
      if (o_.flips) changes += flip_pass(q_work, s);
      if (o_.smoothing || o_.facet_smoothing) changes += smooth_pass(q_work, s);
      if (changes == 0) break;
    }
    compact();
    s.tets_after = m_.tets.size();
    for (PointClass c : cls_) {
      s.fixed_points += c == PointClass::Fixed;
      s.facet_points += c == PointClass::Facet;
      s.free_points += c == PointClass::Free;
    }
    return s;
  }

 private:
  TetMesh& m_;
  const ImproveOptions& o_;
  std::vector<std::vector<Index>> inc_;       // per point: its live tets
  std::vector<std::array<Index, 3>> cfaces_;  // constrained faces, sorted corners, sorted list
  std::vector<PointClass> cls_;
  std::vector<char> on_cface_;  // per point: on a constrained face
  // Work already done: a tet whose flips were all tried and whose neighbourhood has not changed
  // since; a point whose smoothing was tried and whose star has not changed since.
  std::vector<char> tried_, dirty_;
  std::vector<signed char> axis_;                                   // Facet points: the coordinate they keep
  std::vector<std::pair<std::array<Index, 3>, SurfaceId>> marker_;  // sorted corners -> surface

  // Every decision compares squared qualities (improve_quality^2, signed).
  double q(const Tet& t) const {
    return quality2(m_.points[t[0]], m_.points[t[1]], m_.points[t[2]], m_.points[t[3]]);
  }
  double angle_cos(const Tet& t) const {
    return smallest_angle_cos(m_.points[t[0]], m_.points[t[1]], m_.points[t[2]], m_.points[t[3]]);
  }
  double star_angle_cos(Index v) const {
    double c = -1;
    for (Index t : inc_[v]) c = std::max(c, angle_cos(m_.tets[t]));
    return c;
  }
  bool positive(const Tet& t) const {
    return exact::orientation(m_.points[t[0]], m_.points[t[1]], m_.points[t[2]], m_.points[t[3]]) > 0;
  }
  bool constrained(Index a, Index b, Index c) const {
    if (!on_cface_[a] || !on_cface_[b] || !on_cface_[c]) return false;
    return std::binary_search(cfaces_.begin(), cfaces_.end(), sorted3(a, b, c));
  }

  // Constrained: the model's surface faces, the outer boundary, any face between two regions.
  void constrain_faces() {
    for (size_t i = 0; i < m_.faces.size(); ++i) {
      const auto& f = m_.faces[i];
      cfaces_.push_back(sorted3(f[0], f[1], f[2]));
      marker_.push_back({cfaces_.back(), m_.face_surface[i]});
    }
    std::sort(marker_.begin(), marker_.end());
    std::vector<std::pair<std::array<Index, 3>, Index>> all;
    all.reserve(4 * m_.tets.size());
    for (Index t = 0; t < static_cast<Index>(m_.tets.size()); ++t) {
      const Tet& k = m_.tets[t];
      for (int i = 0; i < 4; ++i) all.push_back({sorted3(k[(i + 1) % 4], k[(i + 2) % 4], k[(i + 3) % 4]), t});
    }
    std::sort(all.begin(), all.end());
    for (size_t i = 0; i < all.size();) {
      size_t j = i + 1;
      while (j < all.size() && all[j].first == all[i].first) ++j;
      if (j - i == 1 || m_.tet_region[all[i].second] != m_.tet_region[all[i + 1].second])
        cfaces_.push_back(all[i].first);
      i = j;
    }
    std::sort(cfaces_.begin(), cfaces_.end());
    cfaces_.erase(std::unique(cfaces_.begin(), cfaces_.end()), cfaces_.end());
    on_cface_.assign(m_.points.size(), 0);
    for (const auto& f : cfaces_)
      for (Index v : f) on_cface_[v] = 1;
  }

  void classify_points(const std::vector<char>& fixed) {
    const size_t n = m_.points.size();
    cls_.assign(n, PointClass::Free);
    axis_.assign(n, -1);
    std::vector<std::vector<Index>> pf(n);  // constrained faces at each point
    for (Index f = 0; f < static_cast<Index>(cfaces_.size()); ++f)
      for (Index v : cfaces_[f]) pf[v].push_back(f);
    for (size_t v = 0; v < n; ++v) {
      const bool pinned = (v < fixed.size() && fixed[v]) ||
                          (v < m_.point_well.size() && m_.point_well[v] != kNone) || inc_[v].empty();
      if (pinned) {
        cls_[v] = PointClass::Fixed;
      } else if (!pf[v].empty()) {
        axis_[v] = static_cast<signed char>(facet_axis(static_cast<Index>(v), pf[v]));
        cls_[v] = axis_[v] >= 0 && o_.facet_smoothing ? PointClass::Facet : PointClass::Fixed;
      } else if (!o_.smoothing) {
        cls_[v] = PointClass::Fixed;
      }
    }
  }

  // The coordinate (0, 1, 2) that every constrained face at v shares exactly, when those faces
  // form a closed fan around v on one surface (v inside one planar facet); else -1.
  int facet_axis(Index v, const std::vector<Index>& faces) const {
    std::vector<Index> rim;  // the other two corners of each face
    for (Index f : faces)
      for (Index w : cfaces_[f])
        if (w != v) rim.push_back(w);
    std::vector<Index> sorted = rim;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < sorted.size(); i += 2)  // closed fan: every rim point in exactly two faces
      if (i + 1 >= sorted.size() || sorted[i] != sorted[i + 1] ||
          (i + 2 < sorted.size() && sorted[i + 2] == sorted[i]))
        return -1;
    if (surface_of_faces(faces) < -1) return -1;
    for (int ax = 0; ax < 3; ++ax) {
      bool all = true;
      for (Index w : rim) all = all && m_.points[w][ax] == m_.points[v][ax];
      if (all) return ax;
    }
    return -1;
  }

  // The one surface marker of these faces (-1: boundary faces with no marker), or -2 if several.
  int surface_of_faces(const std::vector<Index>& faces) const {
    int s = std::numeric_limits<int>::min();
    for (Index f : faces) {
      auto it = std::lower_bound(marker_.begin(), marker_.end(), std::make_pair(cfaces_[f], kNoSurface - 1));
      const int sf = (it != marker_.end() && it->first == cfaces_[f]) ? it->second : -1;
      if (s == std::numeric_limits<int>::min()) s = sf;
      if (sf != s) return -2;
    }
    return s;
  }

  // Live tets containing all of the given points (2 or 3): the first point's tets, filtered by
  // stamps of the others' (linear in the lists' lengths). Into `out`; false when more than fit
  // (then the caller leaves that place alone).
  bool tets_with(std::initializer_list<Index> pts, Small<Index, 64>& out) {
    out.n = 0;
    auto it = pts.begin();
    const Index first = *it++;
    const unsigned s1 = ++stamp_now_;
    for (Index t : inc_[*it]) stamp_[t] = s1;
    ++it;
    const unsigned s2 = it != pts.end() ? ++stamp_now_ : s1;
    if (it != pts.end())
      for (Index t : inc_[*it])
        if (stamp_[t] == s1) stamp_[t] = s2;
    for (Index t : inc_[first])
      if (stamp_[t] == s2 && !out.push(t)) return false;
    return true;
  }
  std::vector<unsigned> stamp_;    // per tet
  const double q_bad_ = 1.0 / 36;  // squared quality of aspect ratio 6

  // The median-dual control volumes (a quarter of each tet's volume per corner): no operation makes
  // one smaller where it is, or becomes, below 1/100 of the mesher's median (the explicit time step
  // scales with the smallest). Measured without it: 1/2935 -> 1/3340 and 75,149 -> 91,006 steps.
  std::vector<double> cv_;
  double cv_floor_ = 0;
  void init_control_volumes() {
    cv_.assign(m_.points.size(), 0.0);
    for (const Tet& t : m_.tets)
      for (Index v : t) cv_[v] += quarter(t);
    std::vector<double> live;
    for (double c : cv_)
      if (c > 0) live.push_back(c);
    if (live.empty()) return;
    std::nth_element(live.begin(), live.begin() + static_cast<std::ptrdiff_t>(live.size() / 2), live.end());
    cv_floor_ = live[live.size() / 2] / 100;
  }
  double quarter(const Tet& t) const {
    return tet_volume(m_.points[t[0]], m_.points[t[1]], m_.points[t[2]], m_.points[t[3]]) / 4;
  }
  using CvChange = Small<std::pair<Index, double>, 64>;
  static bool accumulate(CvChange& d, Index v, double dv) {
    for (size_t i = 0; i < d.size(); ++i)
      if (d[i].first == v) return d[i].second += dv, true;
    return d.push({v, dv});
  }
  bool cv_allowed(const CvChange& d) const {
    for (const auto& [v, dv] : d) {
      const double now = cv_[v], next = now + dv;
      if (next < now - 1e-12 * now && next < cv_floor_) return false;
    }
    return true;
  }
  void apply(const CvChange& d) {
    for (const auto& [v, dv] : d) cv_[v] += dv;
  }
  unsigned stamp_now_ = 0;

  void kill(Index t) {
    for (Index v : m_.tets[t]) {
      auto& l = inc_[v];
      l.erase(std::find(l.begin(), l.end(), t));
    }
    m_.tet_region[t] = kDead;
  }
  Index add(const Tet& t, RegionId r) {
    const auto id = static_cast<Index>(m_.tets.size());
    m_.tets.push_back(t);
    m_.tet_region.push_back(r);
    tried_.push_back(0);
    stamp_.push_back(0);
    for (Index v : t) inc_[v].push_back(id);
    return id;
  }
  bool alive(Index t) const { return m_.tet_region[t] != kDead; }

  // Replace `old` by `fresh` if every fresh tet is positive and the worst quality rises.
  template <class Old, class Fresh>
  bool replace(const Old& old, const Fresh& fresh, double old_min) {
    double new_min = std::numeric_limits<double>::max();
    int bad = 0;
    for (const Tet& t : fresh) {
      const double qt = q(t);
      new_min = std::min(new_min, qt);
      bad += qt < q_bad_;
      if (!(new_min > old_min * kFlipGain + 1e-15)) return false;
    }
    for (Index t : old) bad -= q(m_.tets[t]) < q_bad_;
    if (bad > 0) return false;  // never more tets above the aspect ratio the targets count
    double old_cos = kCos5;
    for (Index t : old) old_cos = std::max(old_cos, angle_cos(m_.tets[t]));
    for (const Tet& t : fresh)
      if (angle_cos(t) > old_cos + 1e-12) return false;
    CvChange d;
    bool fits = true;
    for (Index t : old)
      for (Index v : m_.tets[t]) fits = fits && accumulate(d, v, -quarter(m_.tets[t]));
    for (const Tet& t : fresh)
      for (Index v : t) fits = fits && accumulate(d, v, quarter(t));
    if (!fits || !cv_allowed(d)) return false;
    for (const Tet& t : fresh)
      if (!positive(t)) return false;
    apply(d);
    const RegionId r = m_.tet_region[old[0]];
    for (Index t : old) kill(t);
    for (const Tet& t : fresh) add(t, r);
    for (const Tet& t : fresh)
      for (Index v : t) {
        dirty_[v] = 1;
        for (Index u : inc_[v]) tried_[u] = 0;
      }
    return true;
  }

  // 2-3 flip of the face of tet t opposite its corner i.
  bool flip23(Index t, int i) {
    const Tet k = m_.tets[t];
    const Index d = k[i];
    Index a = k[(i + 1) % 4], b = k[(i + 2) % 4], c = k[(i + 3) % 4];
    if (constrained(a, b, c)) return false;
    Small<Index, 64> two;
    if (!tets_with({a, b, c}, two) || two.size() != 2) return false;
    const Index u = two[0] == t ? two[1] : two[0];
    if (m_.tet_region[u] != m_.tet_region[t]) return false;
    Index e = kNone;
    for (Index w : m_.tets[u])
      if (w != a && w != b && w != c) e = w;
    if (!positive({a, b, c, d})) std::swap(a, b);
    const double old_min = std::min(q(m_.tets[t]), q(m_.tets[u]));
    const std::array<Index, 2> old{t, u};
    const std::array<Tet, 3> fresh{Tet{a, b, e, d}, Tet{b, c, e, d}, Tet{c, a, e, d}};
    return replace(old, fresh, old_min);
  }

  // Edge removal: the n tets around the interior edge (a, b) become 2 (n - 2) tets, the ring
  // triangulated as the best fan.
  bool remove_edge(Index a, Index b) {
    Small<Index, 64> around;
    if (!tets_with({a, b}, around)) return false;
    const size_t n = around.size();
    if (n < 3 || n > 7) return false;
    const RegionId r = m_.tet_region[around[0]];
    Small<std::array<Index, 2>, 7> links;  // the two other corners of each tet
    double old_min = std::numeric_limits<double>::max();
    for (Index t : around) {
      if (m_.tet_region[t] != r) return false;
      std::array<Index, 2> l{};
      int j = 0;
      for (Index w : m_.tets[t])
        if (w != a && w != b) l[j++] = w;
      links.push(l);
      old_min = std::min(old_min, q(m_.tets[t]));
    }
    // Chain the links into the ring around the edge.
    std::array<Index, 8> ring{links[0][0], links[0][1]};
    size_t nring = 2;
    std::array<char, 7> used{};
    used[0] = 1;
    while (nring < n) {
      bool found = false;
      for (size_t j = 0; j < n && !found; ++j) {
        if (used[j]) continue;
        if (links[j][0] == ring[nring - 1])
          ring[nring++] = links[j][1], found = true;
        else if (links[j][1] == ring[nring - 1])
          ring[nring++] = links[j][0], found = true;
        if (found) used[j] = 1;
      }
      if (!found) return false;  // not a closed ring: the edge is on the boundary
    }
    for (size_t j = 0; j < n; ++j)
      if (constrained(a, b, ring[j])) return false;
    if (!positive({a, b, ring[0], ring[1]}))
      std::reverse(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(n));
    Small<Tet, 10> best, fresh;
    double best_min = old_min;
    for (size_t k = 0; k < (n == 3 ? 1 : n); ++k) {
      fresh.n = 0;
      double mn = std::numeric_limits<double>::max();
      for (size_t j = 1; j + 1 < n && mn > best_min; ++j) {  // a fan no better than the best: dropped
        const Index p = ring[k], s = ring[(k + j) % n], t = ring[(k + j + 1) % n];
        fresh.push({p, s, t, b});
        fresh.push({p, t, s, a});
        mn = std::min({mn, q(fresh[fresh.size() - 2]), q(fresh[fresh.size() - 1])});
      }
      if (mn > best_min * kFlipGain) best_min = mn, best = fresh;
    }
    return best.size() > 0 && replace(around, best, old_min);
  }

  size_t flip_pass(double q_work, ImproveStats& s) {
    std::vector<std::pair<double, Index>> work;
    for (Index t = 0; t < static_cast<Index>(m_.tets.size()); ++t)
      if (alive(t)) {
        const double qt = q(m_.tets[t]);
        if (qt < q_work) work.push_back({qt, t});
      }
    std::sort(work.begin(), work.end());
    size_t changes = 0;
    for (const auto& [qt, t] : work) {
      if (!alive(t) || tried_[t]) continue;
      tried_[t] = 1;
      bool done = false;
      for (int i = 0; i < 4 && !done; ++i)
        if (flip23(t, i)) done = true, ++s.flips23;
      static constexpr int kEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
      for (int e = 0; e < 6 && !done; ++e)
        if (remove_edge(m_.tets[t][kEdge[e][0]], m_.tets[t][kEdge[e][1]])) done = true, ++s.edge_removals;
      changes += done;
    }
    return changes;
  }

  // The worst quality of v's tets with v at x; -inf when one is not positive in floating point.
  double star_min(Index v, const Vec3& x, int* bad = nullptr) const {
    double mn = std::numeric_limits<double>::max();
    for (Index t : inc_[v]) {
      std::array<Vec3, 4> p;
      for (int i = 0; i < 4; ++i) p[i] = m_.tets[t][i] == v ? x : m_.points[m_.tets[t][i]];
      const double qt = quality2(p[0], p[1], p[2], p[3]);
      mn = std::min(mn, qt);
      if (bad) *bad += qt < q_bad_;
    }
    return mn;
  }

  bool star_positive(Index v) const {
    for (Index t : inc_[v])
      if (!positive(m_.tets[t])) return false;
    return true;
  }

  // Moves v to where its worst tet is best: the centroid of its link, then steepest ascent on the
  // worst tet's quality (finite differences), with the step halved until the worst rises.
  bool smooth(Index v) {
    const Vec3 x0 = m_.points[v];
    const int keep = cls_[v] == PointClass::Facet ? axis_[v] : -1;
    double f0 = star_min(v, x0);
    Vec3 centroid{};
    double len = std::numeric_limits<double>::max();
    size_t k = 0;
    for (Index t : inc_[v])
      for (Index w : m_.tets[t])
        if (w != v) centroid += m_.points[w], ++k, len = std::min(len, distance(m_.points[w], x0));
    centroid = centroid / static_cast<double>(k);
    auto project = [&](Vec3 x) {
      if (keep >= 0) x[keep] = x0[keep];
      return x;
    };
    Vec3 x = x0;
    double f = f0;
    if (const Vec3 c = project(centroid); star_min(v, c) > f) x = c, f = star_min(v, c);
    for (int it = 0; it < kSmoothIterations; ++it) {
      // Gradient of the worst tet's quality at x.
      Index worst = kNone;
      double wq = std::numeric_limits<double>::max();
      for (Index t : inc_[v]) {
        std::array<Vec3, 4> p;
        for (int i = 0; i < 4; ++i) p[i] = m_.tets[t][i] == v ? x : m_.points[m_.tets[t][i]];
        const double qt = quality2(p[0], p[1], p[2], p[3]);
        if (qt < wq) wq = qt, worst = t;
      }
      const double h = 1e-4 * len;
      Vec3 g{};
      for (int ax = 0; ax < 3; ++ax) {
        if (ax == keep) continue;
        std::array<Vec3, 4> p, pm;
        for (int i = 0; i < 4; ++i) p[i] = m_.tets[worst][i] == v ? x : m_.points[m_.tets[worst][i]];
        pm = p;
        for (int i = 0; i < 4; ++i)
          if (m_.tets[worst][i] == v) p[i][ax] += h, pm[i][ax] -= h;
        g[ax] = (quality2(p[0], p[1], p[2], p[3]) - quality2(pm[0], pm[1], pm[2], pm[3])) / (2 * h);
      }
      const double gn = norm(g);
      if (!(gn > 0)) break;
      bool moved = false;
      for (double step = 0.2 * len; step > 2e-3 * len; step *= 0.5) {
        const Vec3 y = project(x + (step / gn) * g);
        const double fy = star_min(v, y);
        if (fy > f) {
          x = y, f = fy, moved = true;
          break;
        }
      }
      if (!moved) break;
    }
    if (!(f > f0 * kSmoothGain + 1e-15)) return false;
    int bad0 = 0, bad1 = 0;
    star_min(v, x0, &bad0);
    star_min(v, x, &bad1);
    if (bad1 > bad0) return false;
    const double cos0 = std::max(kCos5, star_angle_cos(v));
    CvChange d;
    bool fits = true;
    for (Index t : inc_[v])
      for (Index w : m_.tets[t]) fits = fits && accumulate(d, w, -quarter(m_.tets[t]));
    m_.points[v] = x;
    for (Index t : inc_[v])
      for (Index w : m_.tets[t]) fits = fits && accumulate(d, w, quarter(m_.tets[t]));
    if (fits && cv_allowed(d) && star_angle_cos(v) <= cos0 + 1e-12 && star_positive(v)) {
      apply(d);
      for (Index t : inc_[v]) {
        tried_[t] = 0;
        for (Index w : m_.tets[t]) dirty_[w] = 1;
      }
      return true;
    }
    m_.points[v] = x0;
    return false;
  }

  size_t smooth_pass(double q_work, ImproveStats& s) {
    std::vector<std::pair<double, Index>> work;  // (worst quality at the point, point)
    std::vector<double> worst(m_.points.size(), std::numeric_limits<double>::max());
    for (Index t = 0; t < static_cast<Index>(m_.tets.size()); ++t) {
      if (!alive(t)) continue;
      const double qt = q(m_.tets[t]);
      if (qt < q_work)
        for (Index v : m_.tets[t]) worst[v] = std::min(worst[v], qt);
    }
    for (Index v = 0; v < static_cast<Index>(worst.size()); ++v)
      if (worst[v] < q_work && cls_[v] != PointClass::Fixed && dirty_[v]) work.push_back({worst[v], v});
    std::sort(work.begin(), work.end());
    size_t changes = 0;
    for (const auto& [wq, v] : work) {
      dirty_[v] = 0;
      if (!smooth(v)) continue;
      ++changes;
      ++(cls_[v] == PointClass::Facet ? s.facet_smoothed : s.smoothed);
    }
    return changes;
  }

  void compact() {
    size_t j = 0;
    for (size_t t = 0; t < m_.tets.size(); ++t) {
      if (m_.tet_region[t] == kDead) continue;
      m_.tets[j] = m_.tets[t];
      m_.tet_region[j] = m_.tet_region[t];
      ++j;
    }
    m_.tets.resize(j);
    m_.tet_region.resize(j);
  }
};

}  // namespace

namespace {
std::vector<double> region_volumes(const TetMesh& m, size_t regions) {
  std::vector<double> vol(regions, 0.0);
  for (size_t t = 0; t < m.tets.size(); ++t) {
    const auto& k = m.tets[t];
    const RegionId r = m.tet_region[t];
    if (r >= 0 && static_cast<size_t>(r) < regions)
      vol[r] += tet_volume(m.points[k[0]], m.points[k[1]], m.points[k[2]], m.points[k[3]]);
  }
  return vol;
}
}  // namespace

std::vector<std::string> improvement_kept(const TetMesh& before, const TetMesh& after, size_t num_fixed,
                                          double volume_rel) {
  std::vector<std::string> broken;
  auto where = [](const Vec3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x, p.y, p.z); };
  if (after.points.size() != before.points.size())
    broken.push_back(
        fmt::format("the number of points changed from {} to {}", before.points.size(), after.points.size()));
  for (size_t i = 0; i < std::min(num_fixed, std::min(before.points.size(), after.points.size())); ++i)
    if (!(after.points[i] == before.points[i])) {
      broken.push_back(fmt::format("PLC vertex or well node {} moved from {} to {}", i,
                                   where(before.points[i]), where(after.points[i])));
      break;
    }
  if (after.point_well != before.point_well) broken.push_back("the well markers of the points changed");
  if (after.faces != before.faces || after.face_surface != before.face_surface)
    broken.push_back("the faces on the model's surfaces or their surface markers changed");
  for (size_t t = 0; t < after.tets.size(); ++t) {
    const auto& k = after.tets[t];
    const auto& p = after.points;
    if (exact::orientation(p[k[0]], p[k[1]], p[k[2]], p[k[3]]) <= 0) {
      broken.push_back(
          fmt::format("tet {} is flat or inverted (exact orientation) near {}", t, where(p[k[0]])));
      break;
    }
  }
  const size_t regions = before.region_names.size();
  for (size_t t = 0; t < after.tets.size(); ++t)
    if (after.tet_region[t] < 0 || static_cast<size_t>(after.tet_region[t]) >= regions) {
      broken.push_back(
          fmt::format("tet {} has region {} (not one of the model's {})", t, after.tet_region[t], regions));
      return broken;
    }
  const std::vector<double> v0 = region_volumes(before, regions), v1 = region_volumes(after, regions);
  for (size_t r = 0; r < regions; ++r) {
    const double rel = std::abs(v1[r] - v0[r]) / std::max(std::abs(v0[r]), 1e-300);
    if (!(rel <= volume_rel))
      broken.push_back(
          fmt::format("region {} has volume {:.15g} m^3 where the mesher's mesh had {:.15g} m^3 "
                      "({:.2e} relative)",
                      after.region_names[r], v1[r], v0[r], rel));
  }
  return broken;
}

ImproveStats improve_mesh(TetMesh& mesh, const std::vector<char>& fixed, const ImproveOptions& options) {
  const auto t0 = Clock::now();
  ImproveStats s;
  if (options.enabled && !mesh.tets.empty()) s = Improver(mesh, fixed, options).run();
  s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return s;
}

}  // namespace sbrm
