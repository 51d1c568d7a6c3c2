#include "meshing/plc_writers.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include "core/error.hpp"
#include "core/io/text_file.hpp"
#include "core/io/vtu_writer.hpp"

namespace sbrm {

void write_surface_vtu(const std::filesystem::path& path, const SurfaceMesh& sm, const Plc& plc) {
  VtuMesh v;
  v.points = sm.points;
  std::vector<std::int32_t> surf, front, back;
  std::vector<double> nonplanar;
  // The PLC's triangles of facet f start at the first triangle with triangle_facet == f.
  std::vector<Index> first_tri(sm.quads.size() + sm.tris.size(), kNone);
  for (size_t t = plc.triangle_facet.size(); t-- > 0;)
    first_tri[plc.triangle_facet[t]] = static_cast<Index>(t);
  for (size_t q = 0; q < sm.quads.size(); ++q) {
    const auto& c = sm.quads[q];
    v.add_cell(kVtkQuad, {c[0], c[1], c[2], c[3]});
    surf.push_back(sm.quad_surface[q]);
    const auto& r = plc.triangle_regions[first_tri[q]];
    front.push_back(r[0]);
    back.push_back(r[1]);
    nonplanar.push_back(
        quad_nonplanarity(sm.points[c[0]], sm.points[c[1]], sm.points[c[2]], sm.points[c[3]]));
  }
  for (size_t t = 0; t < sm.tris.size(); ++t) {
    const auto& c = sm.tris[t];
    v.add_cell(kVtkTriangle, {c[0], c[1], c[2]});
    surf.push_back(sm.tri_surface[t]);
    const auto& r = plc.triangle_regions[first_tri[sm.quads.size() + t]];
    front.push_back(r[0]);
    back.push_back(r[1]);
    nonplanar.push_back(0.0);
  }
  v.cell_fields.push_back(int_field("surface_id", std::move(surf)));
  v.cell_fields.push_back(int_field("region_front", std::move(front)));
  v.cell_fields.push_back(int_field("region_back", std::move(back)));
  v.cell_fields.push_back(real_field("non_planarity", std::move(nonplanar)));
  write_vtu(path, v);
}

void write_poly(const std::filesystem::path& path, const Plc& plc) {
  TextFile out(path);
  out.print("# sbrm PLC: {} points, {} triangular facets (marker = surface id + 1), {} regions\n",
            plc.points.size(), plc.triangles.size(), plc.seeds.size());
  for (size_t s = 0; s < plc.surfaces.size(); ++s)
    out.print("# surface {} marker {}: {}\n", s, s + 1, plc.surfaces[s].name);
  out.print("# Part 1 - nodes\n{} 3 0 0\n", plc.points.size());
  for (size_t i = 0; i < plc.points.size(); ++i) {
    const Vec3& p = plc.points[i];
    out.print("{} {} {} {}\n", i, p.x, p.y, p.z);
  }
  out.print("# Part 2 - facets\n{} 1\n", plc.triangles.size());
  for (size_t t = 0; t < plc.triangles.size(); ++t) {
    const auto& v = plc.triangles[t];
    out.print("1 0 {}\n3 {} {} {}\n", plc.triangle_surface[t] + 1, v[0], v[1], v[2]);
  }
  out.print("# Part 3 - holes\n0\n# Part 4 - regions (attribute = region index + 1)\n{}\n", plc.seeds.size());
  for (size_t r = 0; r < plc.seeds.size(); ++r) {
    const Vec3& s = plc.seeds[r];
    out.print("{} {} {} {} {} -1\n", r, s.x, s.y, s.z, r + 1);
  }
  out.close();
}

}  // namespace sbrm
