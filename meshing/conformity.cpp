#include "meshing/conformity.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "core/error.hpp"

namespace sbrm {
namespace {

// Triangles binned in a uniform grid over their bounding boxes, for point location.
class TriangleGrid {
 public:
  TriangleGrid(const std::vector<Vec3>& pts, std::vector<std::array<Index, 3>> tris, double tol)
      : pts_(pts), tris_(std::move(tris)), tol_(tol) {
    if (tris_.empty()) return;
    lo_ = hi_ = pts_[tris_[0][0]];
    double sum = 0;
    for (const auto& t : tris_) {
      for (Index v : t)
        for (int k = 0; k < 3; ++k) {
          lo_[k] = std::min(lo_[k], pts_[v][k]);
          hi_[k] = std::max(hi_[k], pts_[v][k]);
        }
      sum += distance(pts_[t[0]], pts_[t[1]]);
    }
    cell_ = std::max(2 * sum / tris_.size(), 1e-9);
    for (size_t i = 0; i < tris_.size(); ++i) {
      Vec3 a = pts_[tris_[i][0]], b = a;
      for (Index v : tris_[i])
        for (int k = 0; k < 3; ++k) {
          a[k] = std::min(a[k], pts_[v][k]);
          b[k] = std::max(b[k], pts_[v][k]);
        }
      const auto i0 = key(a - Vec3{tol, tol, tol}), i1 = key(b + Vec3{tol, tol, tol});
      for (long long x = i0[0]; x <= i1[0]; ++x)
        for (long long y = i0[1]; y <= i1[1]; ++y)
          for (long long z = i0[2]; z <= i1[2]; ++z) cells_[hash({x, y, z})].push_back(static_cast<Index>(i));
    }
  }
  /// Does p lie on one of the triangles (within tol)?
  bool contains(const Vec3& p) const {
    if (tris_.empty()) return false;
    auto it = cells_.find(hash(key(p)));
    if (it == cells_.end()) return false;
    for (Index i : it->second) {
      const auto& t = tris_[i];
      const Vec3 &a = pts_[t[0]], &b = pts_[t[1]], &c = pts_[t[2]];
      const Vec3 n = cross(b - a, c - a);
      const double n2 = dot(n, n);
      if (n2 == 0) continue;
      const double ln = std::sqrt(n2);
      if (std::abs(dot(p - a, n)) / ln > tol_) continue;
      const double l0 = dot(cross(c - b, p - b), n) / n2, l1 = dot(cross(a - c, p - c), n) / n2;
      const double l2 = 1 - l0 - l1;
      const double slack = tol_ * ln / std::max({dot(b - a, b - a), dot(c - b, c - b), dot(a - c, a - c)});
      if (l0 >= -slack && l1 >= -slack && l2 >= -slack) return true;
    }
    return false;
  }

 private:
  std::array<long long, 3> key(const Vec3& p) const {
    return {static_cast<long long>(std::floor((p.x - lo_.x) / cell_)),
            static_cast<long long>(std::floor((p.y - lo_.y) / cell_)),
            static_cast<long long>(std::floor((p.z - lo_.z) / cell_))};
  }
  static long long hash(const std::array<long long, 3>& k) {
    return (k[0] * 73856093LL) ^ (k[1] * 19349663LL) ^ (k[2] * 83492791LL);
  }
  const std::vector<Vec3>& pts_;
  std::vector<std::array<Index, 3>> tris_;
  double tol_;
  Vec3 lo_, hi_;
  double cell_ = 1;
  std::unordered_map<long long, std::vector<Index>> cells_;
};

double area(const Vec3& a, const Vec3& b, const Vec3& c) { return 0.5 * norm(cross(b - a, c - a)); }

}  // namespace

bool Conformity::ok(double rel_tol) const {
  for (const auto& s : surfaces)
    if (s.faces_off_surface || s.facets_uncovered) return false;
  return max_area_rel_error <= rel_tol;
}

Conformity boundary_conformity(const Plc& plc, const TetMesh& mesh, double tol) {
  Conformity c;
  const size_t ns = plc.surfaces.size();
  c.surfaces.resize(ns);
  std::vector<std::vector<std::array<Index, 3>>> plc_tris(ns), mesh_tris(ns);
  for (size_t t = 0; t < plc.triangles.size(); ++t) {
    const int s = plc.triangle_surface[t];
    plc_tris[s].push_back(plc.triangles[t]);
    const auto& v = plc.triangles[t];
    c.surfaces[s].plc_area += area(plc.points[v[0]], plc.points[v[1]], plc.points[v[2]]);
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const int s = mesh.face_surface[f];
    if (s < 0 || s >= static_cast<int>(ns)) continue;
    mesh_tris[s].push_back(mesh.faces[f]);
    const auto& v = mesh.faces[f];
    c.surfaces[s].mesh_area += area(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]]);
    ++c.surfaces[s].faces;
  }
  for (size_t s = 0; s < ns; ++s) {
    SurfaceConformity& sc = c.surfaces[s];
    sc.name = plc.surfaces[s].name;
    const TriangleGrid on_plc(plc.points, plc_tris[s], tol);
    for (const auto& v : mesh_tris[s])
      if (!on_plc.contains((mesh.points[v[0]] + mesh.points[v[1]] + mesh.points[v[2]]) / 3.0))
        ++sc.faces_off_surface;
    const TriangleGrid on_mesh(mesh.points, mesh_tris[s], tol);
    for (const auto& v : plc_tris[s])
      if (!on_mesh.contains((plc.points[v[0]] + plc.points[v[1]] + plc.points[v[2]]) / 3.0))
        ++sc.facets_uncovered;
    const double rel =
        sc.plc_area > 0 ? std::abs(sc.mesh_area - sc.plc_area) / sc.plc_area : (sc.mesh_area > 0 ? 1.0 : 0.0);
    c.max_area_rel_error = std::max(c.max_area_rel_error, rel);
  }
  return c;
}

ConformityTolerance conformity_tolerance(double facet_distance, double box_diagonal) {
  if (facet_distance > 0) return {facet_distance, 5e-3};
  return {1e-6 * box_diagonal, 1e-9};
}

MeshExactness mesh_exactness(const std::vector<double>& mesh_volume, const std::vector<double>& exact,
                             const Conformity& conformity, const ConformityTolerance& tol) {
  SBRM_REQUIRE(mesh_volume.size() == exact.size(), "mesh_exactness: " << mesh_volume.size()
                                                                      << " mesh volumes for " << exact.size()
                                                                      << " regions");
  MeshExactness e;
  for (size_t r = 0; r < exact.size(); ++r) {
    const double rel = exact[r] > 0 ? std::abs(mesh_volume[r] - exact[r]) / exact[r] : 0.0;
    if (e.worst_region < 0 || rel > e.worst_volume_rel_error) {
      e.worst_volume_rel_error = rel;
      e.worst_region = static_cast<int>(r);
    }
  }
  e.conformity_ok = conformity.ok(tol.area_rel);
  return e;
}

}  // namespace sbrm
