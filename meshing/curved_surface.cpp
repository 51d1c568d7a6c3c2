#include "meshing/curved_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace sbrm {

std::vector<Point2> distance_coordinates(const StructuredGrid& g) {
  std::vector<Point2> d(g.points.size());
  for (int j = 0; j < g.nv; ++j)
    for (int i = 0; i < g.nu; ++i) {
      const size_t k = i + static_cast<size_t>(g.nu) * j;
      d[k][0] = i == 0 ? 0.0 : d[k - 1][0] + distance(g.at(i - 1, j), g.at(i, j));
      d[k][1] = j == 0 ? 0.0 : d[k - g.nu][1] + distance(g.at(i, j - 1), g.at(i, j));
    }
  return d;
}

double triangle_aspect_ratio(const Vec3& A, const Vec3& B, const Vec3& C) {
  const double a = distance(B, C), b = distance(A, C), c = distance(A, B);
  const double s = 0.5 * (a + b + c);
  const double den = 8 * (s - a) * (s - b) * (s - c);
  return den > 0 ? a * b * c / den : std::numeric_limits<double>::infinity();
}

namespace {

// Point location in the structured triangulation of the grid (each cell split along (i,j)-(i+1,j+1)),
// through a bucket grid over the triangles' 2D bounding boxes.
class StructuredLocator {
 public:
  StructuredLocator(const StructuredGrid& g, const std::vector<Point2>& c) : g_(g), c_(c) {
    for (int j = 0; j + 1 < g.nv; ++j)
      for (int i = 0; i + 1 < g.nu; ++i) {
        const Index a = id(i, j), b = id(i + 1, j), cc = id(i + 1, j + 1), d = id(i, j + 1);
        tris_.push_back({a, b, cc});
        tris_.push_back({a, cc, d});
      }
    lo_ = hi_ = c[0];
    for (const auto& p : c)
      for (int k = 0; k < 2; ++k) {
        lo_[k] = std::min(lo_[k], p[k]);
        hi_[k] = std::max(hi_[k], p[k]);
      }
    n_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(tris_.size()))));
    buckets_.resize(static_cast<size_t>(n_) * n_);
    for (size_t t = 0; t < tris_.size(); ++t) {
      Point2 blo = c[tris_[t][0]], bhi = blo;
      for (Index v : tris_[t])
        for (int k = 0; k < 2; ++k) {
          blo[k] = std::min(blo[k], c[v][k]);
          bhi[k] = std::max(bhi[k], c[v][k]);
        }
      const auto [i0, j0] = bucket(blo);
      const auto [i1, j1] = bucket(bhi);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i)
          buckets_[i + static_cast<size_t>(n_) * j].push_back(static_cast<Index>(t));
    }
  }

  // Barycentric interpolation (eqs. A.2-A.3) of the 3D grid points at q; the containing
  // triangle is the one with the largest minimum barycentric coordinate (robust at edges).
  Vec3 map(const Point2& q) const {
    const auto [bi, bj] = bucket(q);
    double best = -std::numeric_limits<double>::infinity();
    std::array<double, 3> best_l{};
    Index best_t = kNone;
    for (Index t : buckets_[bi + static_cast<size_t>(n_) * bj]) {
      const auto& v = tris_[t];
      const Point2 &p1 = c_[v[0]], &p2 = c_[v[1]], &p3 = c_[v[2]];
      const double det = (p2[0] - p1[0]) * (p3[1] - p1[1]) - (p3[0] - p1[0]) * (p2[1] - p1[1]);
      if (det == 0) continue;
      const double l2 = ((q[0] - p1[0]) * (p3[1] - p1[1]) - (p3[0] - p1[0]) * (q[1] - p1[1])) / det;
      const double l3 = ((p2[0] - p1[0]) * (q[1] - p1[1]) - (q[0] - p1[0]) * (p2[1] - p1[1])) / det;
      const double l1 = 1 - l2 - l3;
      const double m = std::min({l1, l2, l3});
      if (m > best) {
        best = m;
        best_l = {l1, l2, l3};
        best_t = t;
      }
    }
    SBRM_CHECK(best_t != kNone, "point (" << q[0] << ", " << q[1] << ") is outside the structured grid");
    const auto& v = tris_[best_t];
    return best_l[0] * g_.points[v[0]] + best_l[1] * g_.points[v[1]] + best_l[2] * g_.points[v[2]];
  }

 private:
  Index id(int i, int j) const { return static_cast<Index>(i + static_cast<size_t>(g_.nu) * j); }
  std::pair<int, int> bucket(const Point2& p) const {
    auto f = [&](int k) {
      const double w = hi_[k] - lo_[k];
      const int b = w > 0 ? static_cast<int>((p[k] - lo_[k]) / w * n_) : 0;
      return std::clamp(b, 0, n_ - 1);
    };
    return {f(0), f(1)};
  }
  const StructuredGrid& g_;
  const std::vector<Point2>& c_;
  std::vector<std::array<Index, 3>> tris_;
  Point2 lo_{}, hi_{};
  int n_ = 1;
  std::vector<std::vector<Index>> buckets_;
};

}  // namespace

CurvedSurfaceMesh mesh_curved_patch(const CoonsPatch& patch, SurfaceCoordinates kind,
                                    const CurvedSurfaceOptions& o) {
  SBRM_REQUIRE(o.grid_u >= 2 && o.grid_v >= 2, "the structured grid needs at least 2 x 2 points");
  const StructuredGrid g = patch.grid(o.grid_u, o.grid_v);
  std::vector<Point2> c(g.points.size());
  if (kind == SurfaceCoordinates::Distance) {
    c = distance_coordinates(g);
  } else {
    for (int j = 0; j < g.nv; ++j)
      for (int i = 0; i < g.nu; ++i)
        c[i + static_cast<size_t>(g.nu) * j] = {static_cast<double>(i) / (g.nu - 1),
                                                static_cast<double>(j) / (g.nv - 1)};
  }
  // Boundary PSLG: the grid's boundary nodes, counter-clockwise.
  std::vector<Index> ring;
  for (int i = 0; i < g.nu; ++i) ring.push_back(i);
  for (int j = 1; j < g.nv; ++j) ring.push_back(g.nu - 1 + g.nu * j);
  for (int i = g.nu - 2; i >= 0; --i) ring.push_back(i + g.nu * (g.nv - 1));
  for (int j = g.nv - 2; j >= 1; --j) ring.push_back(g.nu * j);
  Pslg2 pslg;
  double longest = 0;
  for (Index r : ring) pslg.points.push_back(c[r]);
  for (size_t k = 0; k < ring.size(); ++k) {
    const Index a = static_cast<Index>(k), b = static_cast<Index>((k + 1) % ring.size());
    pslg.segments.push_back({a, b});
    pslg.segment_tag.push_back(0);
    longest = std::max(
        longest, std::hypot(pslg.points[a][0] - pslg.points[b][0], pslg.points[a][1] - pslg.points[b][1]));
  }
  const TriMesh2 t = constrained_delaunay(pslg, {.min_angle_deg = o.min_angle_deg, .max_edge = longest});
  const StructuredLocator loc(g, c);
  CurvedSurfaceMesh out;
  out.coords = t.points;
  out.triangles = t.triangles;
  out.points.resize(t.points.size());
  for (size_t k = 0; k < t.points.size(); ++k)
    out.points[k] = k < ring.size() ? g.points[ring[k]] : loc.map(t.points[k]);  // boundary nodes exactly
  return out;
}

}  // namespace sbrm
