#include "meshing/surface_fidelity.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <future>

namespace sbrm {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangle = K::Triangle_3;
using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

K::Point_3 pt(const Vec3& v) { return {v.x, v.y, v.z}; }

// Largest distance from the samples of `from` to the triangles of `to` (a tree over them).
double one_sided(const std::vector<Triangle>& from, const Tree& to, double spacing, size_t& samples,
                 Vec3& where) {
  double worst2 = 0;
  for (const Triangle& t : from) {
    const double e =
        std::sqrt(std::max({CGAL::squared_distance(t[0], t[1]), CGAL::squared_distance(t[1], t[2]),
                            CGAL::squared_distance(t[2], t[0])}));
    const int n = std::clamp(static_cast<int>(std::ceil(e / spacing)), 1, 200);
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const double a = static_cast<double>(i) / n, b = static_cast<double>(j) / n, c = 1 - a - b;
        const K::Point_3 p(a * t[0].x() + b * t[1].x() + c * t[2].x(),
                           a * t[0].y() + b * t[1].y() + c * t[2].y(),
                           a * t[0].z() + b * t[1].z() + c * t[2].z());
        if (const double d2 = to.squared_distance(p); d2 > worst2) {
          worst2 = d2;
          where = {p.x(), p.y(), p.z()};
        }
        ++samples;
      }
  }
  return std::sqrt(worst2);
}

}  // namespace

std::vector<SurfaceFidelity> surface_fidelity(const Plc& plc, const TetMesh& mesh, double spacing) {
  const size_t ns = plc.surfaces.size();
  std::vector<std::vector<Triangle>> surf(ns), faces(ns);
  double area = 0;
  for (size_t t = 0; t < plc.triangles.size(); ++t) {
    const auto& v = plc.triangles[t];
    surf[plc.triangle_surface[t]].emplace_back(pt(plc.points[v[0]]), pt(plc.points[v[1]]),
                                               pt(plc.points[v[2]]));
    area += std::sqrt(surf[plc.triangle_surface[t]].back().squared_area());
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const int s = mesh.face_surface[f];
    if (s < 0 || static_cast<size_t>(s) >= ns) continue;
    const auto& v = mesh.faces[f];
    faces[s].emplace_back(pt(mesh.points[v[0]]), pt(mesh.points[v[1]]), pt(mesh.points[v[2]]));
  }
  // About a million samples on each side: (n+1)(n+2)/2 per triangle, n = edge / spacing.
  if (!(spacing > 0)) spacing = std::sqrt(2 * area / 1e6);
  std::vector<SurfaceFidelity> out(ns);
  auto run = [&](size_t s) {
    SurfaceFidelity& f = out[s];
    f.name = plc.surfaces[s].name;
    f.mesh_faces = faces[s].size();
    if (surf[s].empty()) return;
    if (faces[s].empty()) {
      f.mesh_to_surface = 0;
      f.surface_to_mesh = f.symmetric = INFINITY;  // the surface has no mesh faces at all
      return;
    }
    Tree ts(surf[s].cbegin(), surf[s].cend()), tf(faces[s].cbegin(), faces[s].cend());
    ts.accelerate_distance_queries();
    tf.accelerate_distance_queries();
    Vec3 w1, w2;
    f.mesh_to_surface = one_sided(faces[s], ts, spacing, f.samples, w1);
    f.surface_to_mesh = one_sided(surf[s], tf, spacing, f.samples, w2);
    f.symmetric = std::max(f.mesh_to_surface, f.surface_to_mesh);
    f.where = f.mesh_to_surface >= f.surface_to_mesh ? w1 : w2;
  };
  // Two threads: the surfaces alternately.
  auto half = std::async(std::launch::async, [&] {
    for (size_t s = 1; s < ns; s += 2) run(s);
  });
  for (size_t s = 0; s < ns; s += 2) run(s);
  half.get();
  return out;
}

}  // namespace sbrm
