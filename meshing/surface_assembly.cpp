#include "meshing/surface_assembly.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <unordered_map>

#include "core/box_sides.hpp"
#include "meshing/cdt2.hpp"

namespace sbrm {

namespace {

// Points by their exact coordinates: the same doubles give the same id.
class PointRegistry {
 public:
  explicit PointRegistry(std::vector<Vec3>& pts) : pts_(pts) {}
  Index add(const Vec3& p) {
    Key k;
    const double c[3] = {p.x + 0.0, p.y + 0.0, p.z + 0.0};  // -0.0 and 0.0 are one point
    std::memcpy(k.bits, c, sizeof c);
    auto [it, fresh] = map_.emplace(k, static_cast<Index>(pts_.size()));
    if (fresh) pts_.push_back(p);
    return it->second;
  }

 private:
  struct Key {
    std::uint64_t bits[3];
    bool operator==(const Key& o) const {
      return bits[0] == o.bits[0] && bits[1] == o.bits[1] && bits[2] == o.bits[2];
    }
  };
  struct Hash {
    size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;
      for (auto b : k.bits) h = (h ^ b) * 1099511628211ull ^ (h >> 29);
      return static_cast<size_t>(h);
    }
  };
  std::vector<Vec3>& pts_;
  std::unordered_map<Key, Index, Hash> map_;
};

std::string fmt_point(const Vec3& p) { return fmt::format("({:g}, {:g}, {:g})", p.x, p.y, p.z); }

}  // namespace

SurfaceMesh build_surface_mesh(const Model& m, const CurveSampling& s, const SurfaceOptions& o) {
  SurfaceMesh sm;
  PointRegistry reg(sm.points);
  const double tol = m.mesh.tolerance;
  const double h = m.edge_length();

  sm.curve_points.resize(m.curves.size());
  for (size_t c = 0; c < m.curves.size(); ++c)
    for (const Vec3& p : s.curves[c].points) sm.curve_points[c].push_back(reg.add(p));

  // Patch grids: their boundary rows are bit copies of the curve samples, so they get the
  // curves' point ids; interior points are new.
  for (size_t p = 0; p < m.patches.size(); ++p) {
    sm.surfaces.push_back({m.patches[p].name, SurfaceKind::Patch, static_cast<Index>(p)});
    const StructuredGrid& g = sm.patch_grids.emplace_back(patch_grid(m, s, static_cast<Index>(p)));
    std::vector<Index> id(g.points.size());
    for (size_t k = 0; k < g.points.size(); ++k) id[k] = reg.add(g.points[k]);
    auto at = [&](int i, int j) { return id[i + static_cast<size_t>(g.nu) * j]; };
    for (int j = 0; j + 1 < g.nv; ++j)
      for (int i = 0; i + 1 < g.nu; ++i) {
        sm.quads.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
        sm.quad_surface.push_back(static_cast<int>(p));
      }
  }

  // The four vertical corner lines of the box, split at every curve end on them and subdivided
  // to the target edge length; each is shared by two sides.
  const BBox3& b = m.box;
  const double cx[4] = {b.min.x, b.max.x, b.max.x, b.min.x};
  const double cy[4] = {b.min.y, b.min.y, b.max.y, b.max.y};
  std::array<std::vector<Index>, 4> corner_line;
  for (int k = 0; k < 4; ++k) {
    std::vector<Index> ends;
    for (const auto& ids : sm.curve_points)
      for (Index e : {ids.front(), ids.back()}) {
        const Vec3& p = sm.points[e];
        if (std::abs(p.x - cx[k]) <= tol && std::abs(p.y - cy[k]) <= tol) ends.push_back(e);
      }
    std::sort(ends.begin(), ends.end(), [&](Index a, Index c) { return sm.points[a].z < sm.points[c].z; });
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    if (ends.size() < 2)
      throw InvalidInput({{{m.file, 0, 0},
                           "box",
                           fmt::format("no two curves end on the vertical box edge at x = {:g}, y = {:g}; "
                                       "expected the bottom and the top "
                                       "curves of the two sides meeting there (at least) to end on it",
                                       cx[k], cy[k])}});
    std::vector<Index>& line = corner_line[k];
    line.push_back(ends[0]);
    for (size_t e = 1; e < ends.size(); ++e) {
      const double z0 = sm.points[ends[e - 1]].z, z1 = sm.points[ends[e]].z;
      const int n = std::max(1, static_cast<int>(std::ceil((z1 - z0) / h * (1 - 1e-12))));
      for (int i = 1; i < n; ++i) line.push_back(reg.add({cx[k], cy[k], z0 + (z1 - z0) * i / n}));
      line.push_back(ends[e]);
    }
  }

  // The sides: PSLG of the curves lying on the side plane and its two corner lines.
  const int side_corners[4][2] = {{0, 3}, {1, 2}, {0, 1}, {3, 2}};
  const int num_patches = static_cast<int>(m.patches.size());
  CdtOptions cdt;
  cdt.min_angle_deg = o.side_min_angle_deg;
  cdt.max_edge = o.side_max_edge > 0 ? o.side_max_edge : h;
  for (int side = 0; side < 4; ++side) {
    const int axis = side < 2 ? 0 : 1;  // the constant coordinate
    const double value = side == 0 ? b.min.x : side == 1 ? b.max.x : side == 2 ? b.min.y : b.max.y;
    const int u_axis = 1 - axis;  // the horizontal in-plane coordinate; z is the other
    sm.surfaces.push_back({side_name(side), SurfaceKind::Side, side});
    Pslg2 g;
    std::map<Index, Index> local;
    auto loc = [&](Index id) {
      auto [it, fresh] = local.emplace(id, static_cast<Index>(g.points.size()));
      if (fresh) g.points.push_back({sm.points[id][u_axis], sm.points[id].z});
      return it->second;
    };
    std::vector<Index> global;  // local -> global
    auto add_chain = [&](const std::vector<Index>& ids, int tag) {
      for (size_t i = 0; i + 1 < ids.size(); ++i) {
        g.segments.push_back({loc(ids[i]), loc(ids[i + 1])});
        g.segment_tag.push_back(tag);
      }
    };
    int curves_on_side = 0;
    for (size_t c = 0; c < m.curves.size(); ++c) {
      const auto& pts = s.curves[c].points;
      const bool on = std::all_of(pts.begin(), pts.end(),
                                  [&](const Vec3& p) { return std::abs(p[axis] - value) <= tol; });
      if (!on) continue;
      add_chain(sm.curve_points[c], static_cast<int>(c));
      ++curves_on_side;
    }
    for (int k : side_corners[side]) add_chain(corner_line[k], -1 - k);
    global.resize(g.points.size());
    for (const auto& [gid, lid] : local) global[lid] = gid;

    auto tag_name = [&](int tag) {
      if (tag >= 0) return fmt::format("curve '{}'", m.curves[tag].name);
      const int k = -1 - tag;
      return fmt::format("the vertical box edge at x = {:g}, y = {:g}", cx[k], cy[k]);
    };
    if (auto cr = find_crossing(g)) {
      Vec3 p;
      p[axis] = value;
      p[u_axis] = cr->point[0];
      p.z = cr->point[1];
      // Located at the first curve involved (its line in the model file).
      const int tag = cr->tag_a >= 0 ? cr->tag_a : cr->tag_b;
      const SourceLocation where = tag >= 0 ? m.curves[tag].where : SourceLocation{m.file, 0, 0};
      if (cr->tag_a == cr->tag_b)
        throw InvalidInput({{where, side_name(side),
                             fmt::format("{} crosses itself near {}; expected a simple curve",
                                         tag_name(cr->tag_a), fmt_point(p))}});
      throw InvalidInput(
          {{where, side_name(side),
            fmt::format("{} and {} cross near {}; expected them to meet only at shared end points "
                        "(split both at the crossing, or end one on the other, as in the paper's "
                        "figure 2)",
                        tag_name(cr->tag_a), tag_name(cr->tag_b), fmt_point(p))}});
    }
    const TriMesh2 t = constrained_delaunay(g, cdt);
    if (t.triangles.empty())
      throw InvalidInput(
          {{{m.file, 0, 0},
            side_name(side),
            fmt::format("the side is not closed: the {} curve(s) lying on it and its two vertical box edges "
                        "enclose no area; "
                        "expected a bottom and a top curve on every side, ending on the vertical box edges",
                        curves_on_side)}});
    for (size_t i = g.points.size(); i < t.points.size(); ++i) {
      Vec3 p;
      p[axis] = value;
      p[u_axis] = t.points[i][0];
      p.z = t.points[i][1];
      global.push_back(reg.add(p));
      ++sm.num_steiner_side_points;
    }
    // Outward normals: -x, +x, -y, +y.
    Vec3 outward;
    outward[axis] = (side % 2 == 0) ? -1.0 : 1.0;
    for (const auto& tri : t.triangles) {
      std::array<Index, 3> v = {global[tri[0]], global[tri[1]], global[tri[2]]};
      const Vec3 n = cross(sm.points[v[1]] - sm.points[v[0]], sm.points[v[2]] - sm.points[v[0]]);
      if (dot(n, outward) < 0) std::swap(v[1], v[2]);
      sm.tris.push_back(v);
      sm.tri_surface.push_back(num_patches + side);
    }
  }
  return sm;
}

}  // namespace sbrm
