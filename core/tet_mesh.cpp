#include "core/tet_mesh.hpp"

#include "core/error.hpp"

namespace sbrm {

double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return dot(b - a, cross(c - a, d - a)) / 6.0;
}

void check_invariants(const TetMesh& m) {
  const Index np = static_cast<Index>(m.points.size());
  SBRM_CHECK(m.tet_region.size() == m.tets.size(),
             "tet_region has " << m.tet_region.size() << " entries for " << m.tets.size() << " tets");
  SBRM_CHECK(m.face_surface.size() == m.faces.size(), "face_surface size differs from faces");
  SBRM_CHECK(m.point_well.empty() || m.point_well.size() == m.points.size(),
             "point_well size differs from points");
  for (size_t t = 0; t < m.tets.size(); ++t) {
    for (Index v : m.tets[t])
      SBRM_CHECK(v >= 0 && v < np, "tet " << t << " has vertex " << v << " out of range");
    const auto& v = m.tets[t];
    SBRM_CHECK(tet_volume(m.points[v[0]], m.points[v[1]], m.points[v[2]], m.points[v[3]]) > 0,
               "tet " << t << " is not positively oriented");
    SBRM_CHECK(m.tet_region[t] >= 0 && m.tet_region[t] < static_cast<int>(m.region_names.size()),
               "tet " << t << " has region " << m.tet_region[t]);
  }
  for (size_t f = 0; f < m.faces.size(); ++f) {
    for (Index v : m.faces[f])
      SBRM_CHECK(v >= 0 && v < np, "face " << f << " has vertex " << v << " out of range");
    SBRM_CHECK(m.face_surface[f] >= 0 && m.face_surface[f] < static_cast<int>(m.surface_names.size()),
               "face " << f << " has surface " << m.face_surface[f]);
  }
}

}  // namespace sbrm
