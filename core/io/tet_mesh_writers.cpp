#include "core/io/tet_mesh_writers.hpp"

#include <fmt/format.h>
#include <fmt/os.h>

#include <algorithm>

#include "core/error.hpp"
#include "core/io/vtu_writer.hpp"

namespace sbrm {

void write_mesh_vtu(const std::filesystem::path& path, const TetMesh& m, const RegionProperties& props) {
  VtuMesh v;
  v.points = m.points;
  v.connectivity.reserve(4 * m.tets.size());
  for (const auto& t : m.tets) v.add_cell(kVtkTetra, {t[0], t[1], t[2], t[3]});
  std::vector<std::int32_t> region(m.tet_region.begin(), m.tet_region.end());
  std::vector<double> kh, kv, phi;
  for (int r : m.tet_region) {
    kh.push_back(r < static_cast<int>(props.kh_md.size()) ? props.kh_md[r] : 0.0);
    kv.push_back(r < static_cast<int>(props.kv_md.size()) ? props.kv_md[r] : 0.0);
    phi.push_back(r < static_cast<int>(props.porosity.size()) ? props.porosity[r] : 0.0);
  }
  v.cell_fields.push_back(int_field("region", std::move(region)));
  v.cell_fields.push_back(real_field("kh", std::move(kh)));
  v.cell_fields.push_back(real_field("kv", std::move(kv)));
  v.cell_fields.push_back(real_field("porosity", std::move(phi)));
  std::vector<std::int32_t> well(m.points.size(), 0);
  for (size_t i = 0; i < m.point_well.size(); ++i)
    well[i] = m.point_well[i] == kNone ? 0 : m.point_well[i] + 1;
  v.point_fields.push_back(int_field("well_id", std::move(well)));
  write_vtu(path, v);
}

void write_msh41(const std::filesystem::path& path, const TetMesh& m) {
  const size_t nr = m.region_names.size(), ns = m.surface_names.size();
  std::vector<std::vector<size_t>> tets_of(nr), faces_of(ns);
  for (size_t t = 0; t < m.tets.size(); ++t) tets_of[m.tet_region[t]].push_back(t);
  for (size_t f = 0; f < m.faces.size(); ++f) faces_of[m.face_surface[f]].push_back(f);
  auto bbox = [&](auto&& nodes_of) {
    Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
    nodes_of([&](Index v) {
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], m.points[v][k]);
        hi[k] = std::max(hi[k], m.points[v][k]);
      }
    });
    return std::pair{lo, hi};
  };
  auto out = fmt::output_file(path.string());
  out.print("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  size_t nphys = 0;
  for (size_t r = 0; r < nr; ++r) nphys += !tets_of[r].empty();
  for (size_t s = 0; s < ns; ++s) nphys += !faces_of[s].empty();
  out.print("$PhysicalNames\n{}\n", nphys);
  for (size_t s = 0; s < ns; ++s)
    if (!faces_of[s].empty()) out.print("2 {} \"{}\"\n", s + 1, m.surface_names[s]);
  for (size_t r = 0; r < nr; ++r)
    if (!tets_of[r].empty()) out.print("3 {} \"{}\"\n", r + 1, m.region_names[r]);
  out.print("$EndPhysicalNames\n");
  size_t nsurf = 0, nvol = 0;
  for (size_t s = 0; s < ns; ++s) nsurf += !faces_of[s].empty();
  for (size_t r = 0; r < nr; ++r) nvol += !tets_of[r].empty();
  out.print("$Entities\n0 0 {} {}\n", nsurf, nvol);
  for (size_t s = 0; s < ns; ++s) {
    if (faces_of[s].empty()) continue;
    const auto [lo, hi] = bbox([&](auto f) {
      for (size_t i : faces_of[s])
        for (Index v : m.faces[i]) f(v);
    });
    out.print("{} {} {} {} {} {} {} 1 {} 0\n", s + 1, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z, s + 1);
  }
  for (size_t r = 0; r < nr; ++r) {
    if (tets_of[r].empty()) continue;
    const auto [lo, hi] = bbox([&](auto f) {
      for (size_t i : tets_of[r])
        for (Index v : m.tets[i]) f(v);
    });
    out.print("{} {} {} {} {} {} {} 1 {} 0\n", r + 1, lo.x, lo.y, lo.z, hi.x, hi.y, hi.z, r + 1);
  }
  out.print("$EndEntities\n");
  // All nodes in one block, classified on the first volume entity.
  const size_t np = m.points.size();
  const size_t first_vol =
      std::find_if(tets_of.begin(), tets_of.end(), [](const auto& v) { return !v.empty(); }) -
      tets_of.begin();
  out.print("$Nodes\n1 {} 1 {}\n3 {} 0 {}\n", np, np, first_vol + 1, np);
  for (size_t i = 0; i < np; ++i) out.print("{}\n", i + 1);
  for (const Vec3& p : m.points) out.print("{} {} {}\n", p.x, p.y, p.z);
  out.print("$EndNodes\n");
  const size_t ne = m.faces.size() + m.tets.size();
  out.print("$Elements\n{} {} 1 {}\n", nsurf + nvol, ne, ne);
  size_t tag = 1;
  for (size_t s = 0; s < ns; ++s) {
    if (faces_of[s].empty()) continue;
    out.print("2 {} 2 {}\n", s + 1, faces_of[s].size());
    for (size_t i : faces_of[s]) {
      const auto& f = m.faces[i];
      out.print("{} {} {} {}\n", tag++, f[0] + 1, f[1] + 1, f[2] + 1);
    }
  }
  for (size_t r = 0; r < nr; ++r) {
    if (tets_of[r].empty()) continue;
    out.print("3 {} 4 {}\n", r + 1, tets_of[r].size());
    for (size_t i : tets_of[r]) {
      const auto& t = m.tets[i];
      out.print("{} {} {} {} {}\n", tag++, t[0] + 1, t[1] + 1, t[2] + 1, t[3] + 1);
    }
  }
  out.print("$EndElements\n");
  out.close();
}

void write_tetgen_files(const std::filesystem::path& base, const TetMesh& m) {
  {
    auto out = fmt::output_file(base.string() + ".node");
    out.print("# sbrm mesh: {} points; marker = well index + 1 (0: none)\n{} 3 0 1\n", m.points.size(),
              m.points.size());
    for (size_t i = 0; i < m.points.size(); ++i) {
      const Vec3& p = m.points[i];
      const int w = i < m.point_well.size() && m.point_well[i] != kNone ? m.point_well[i] + 1 : 0;
      out.print("{} {} {} {} {}\n", i, p.x, p.y, p.z, w);
    }
    out.close();
  }
  {
    auto out = fmt::output_file(base.string() + ".ele");
    out.print("# sbrm mesh: {} tets; attribute = region index + 1\n{} 4 1\n", m.tets.size(), m.tets.size());
    for (size_t t = 0; t < m.tets.size(); ++t) {
      const auto& v = m.tets[t];
      // TetGen's orientation is the opposite of ours (det[b-a, c-a, d-a] < 0).
      out.print("{} {} {} {} {} {}\n", t, v[0], v[1], v[3], v[2], m.tet_region[t] + 1);
    }
    out.close();
  }
  {
    auto out = fmt::output_file(base.string() + ".face");
    out.print("# sbrm mesh: {} faces on model surfaces; marker = surface index + 1\n{} 1\n", m.faces.size(),
              m.faces.size());
    for (size_t f = 0; f < m.faces.size(); ++f) {
      const auto& v = m.faces[f];
      out.print("{} {} {} {} {}\n", f, v[0], v[1], v[2], m.face_surface[f] + 1);
    }
    out.close();
  }
}

}  // namespace sbrm
