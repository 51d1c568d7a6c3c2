// The model reader's checks on the model as a whole: root causes said before their consequences,
// and the work the options imply, estimated from curve lengths and the box before any work.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "core/model_parser.hpp"

namespace sbrm {
namespace {

// Volume of a regular tetrahedron of edge h: the size TetGen aims at for an edge length h.
double regular_tet_volume(double h) { return h * h * h / (6.0 * std::sqrt(2.0)); }

double polyline_length(const std::vector<Vec3>& p) {
  double l = 0;
  for (size_t i = 1; i < p.size(); ++i) l += distance(p[i - 1], p[i]);
  return l;
}

// "1.2e+11" for an estimate.
std::string count_text(double n) { return n < 1e6 ? fmt::format("{:.0f}", n) : fmt::format("{:.3g}", n); }

}  // namespace

std::optional<Diagnostic> region_tets_over_bound(const Model& m, const std::vector<double>& volumes) {
  double total = 0;
  Index worst = kNone;
  double worst_n = 0;
  for (size_t r = 0; r < m.regions.size() && r < volumes.size(); ++r) {
    double v = m.regions[r].max_volume;
    if (m.mesh.tetgen.max_volume > 0 && (v <= 0 || m.mesh.tetgen.max_volume < v))
      v = m.mesh.tetgen.max_volume;
    if (!(v > 0)) continue;
    const double n = volumes[r] / v;
    total += n;
    if (m.regions[r].max_volume > 0 && n > worst_n) {
      worst_n = n;
      worst = static_cast<Index>(r);
    }
  }
  if (!(total > m.bounds.max_tets) || worst == kNone) return std::nullopt;
  const RegionDef& r = m.regions[worst];
  return Diagnostic{
      r.max_volume_where, fmt::format("region '{}'", r.name),
      fmt::format(
          "max_volume {:g} m^3 in a region of {:.6g} m^3 asks for at least {} tets ({} in all regions), "
          "above the bound mesh.max_tets = {}; raise max_volume, or raise mesh.max_tets (up to {:g}) "
          "if this machine can take it (TetGen needs about 0.5 to 1 KiB per tet)",
          r.max_volume, volumes[worst], count_text(worst_n), count_text(total), count_text(m.bounds.max_tets),
          WorkBounds::kMaxCount)};
}

namespace detail {

void ModelReader::check_root_causes(const YAML::Node& root, const Model& m) {
  for (const char* key : {"curves", "patches"}) {
    const YAML::Node n = root[key];
    if (n.IsDefined() && n.IsSequence() && n.size() == 0)
      error(n, "model",
            fmt::format("no {}: the list is empty; a model needs at least {} (see data/README.md)", key,
                        std::string(key) == "curves"
                            ? "the four curves of its bottom patch and the four of its top patch"
                            : "a bottom and a top patch, each on four curves"));
  }
  // A patch on the same four curves as another is the same surface twice.
  for (size_t q = 1; q < m.patches.size(); ++q) {
    const std::set<Index> cq(m.patches[q].curves.begin(), m.patches[q].curves.end());
    for (size_t p = 0; p < q; ++p)
      if (cq == std::set<Index>(m.patches[p].curves.begin(), m.patches[p].curves.end())) {
        error(m.patches[q].where, fmt::format("patch '{}'", m.patches[q].name),
              fmt::format("uses the same four curves as patch '{}' (line {}): the two are one surface "
                          "twice (a copied entry?); remove one of them",
                          m.patches[p].name, m.patches[p].where.line));
        break;
      }
  }
  // A tolerance as large as a curve merges its two ends: every later message would be about that.
  if (!m.curves.empty()) {
    const auto shortest = std::min_element(
        m.curves.begin(), m.curves.end(),
        [](const CurveDef& a, const CurveDef& b) { return a.curve.length() < b.curve.length(); });
    if (2 * m.mesh.tolerance >= shortest->curve.length()) {
      const YAML::Node t = root["mesh"].IsDefined() && root["mesh"].IsMap()
                               ? root["mesh"]["tolerance"]
                               : YAML::Node(YAML::NodeType::Undefined);
      error(t.IsDefined() ? loc(t) : shortest->where, "mesh options",
            fmt::format("tolerance {:g} m is not small against curve '{}' (length {:.6g} m, line {}): points "
                        "closer than the tolerance are one point, so the curve would collapse; expected a "
                        "tolerance far below the shortest curve (default 1 mm)",
                        m.mesh.tolerance, shortest->name, shortest->curve.length(), shortest->where.line));
    }
  }
}

void ModelReader::check_work_bounds(const YAML::Node& root, Model& m) {
  const YAML::Node mesh = root["mesh"];
  auto option = [&](const char* key) {
    return mesh.IsDefined() && mesh.IsMap() ? mesh[key] : YAML::Node(YAML::NodeType::Undefined);
  };
  for (auto [key, target] :
       {std::pair{"max_points", &m.bounds.max_points}, {"max_tets", &m.bounds.max_tets}}) {
    const YAML::Node n = option(key);
    if (!n.IsDefined()) continue;
    const std::optional<double> v = number(n, "mesh options", key);
    if (!v) return;
    if (*v != std::floor(*v) || *v < 1 || *v > WorkBounds::kMaxCount) {
      error(n, "mesh options",
            fmt::format("{} {:g} must be a whole number from 1 to {:g} (32-bit indices)", key, *v,
                        WorkBounds::kMaxCount));
      return;
    }
    *target = *v;
  }
  const double h = m.edge_length();
  const YAML::Node h_node = option("target_edge_length");
  const SourceLocation h_where = h_node.IsDefined() ? loc(h_node) : loc(root["box"]);
  const std::string h_what = h_node.IsDefined() ? fmt::format("target_edge_length {:g} m", h)
                                                : fmt::format("the default target edge length {:g} m", h);
  // Curve samples, patch grid points (a grid fixes its counts) and side points, in doubles: no
  // count can overflow before it is compared with the bound.
  auto samples = [&](Index c) { return std::max(2.0, std::ceil(m.curves[c].curve.length() / h) + 1); };
  double curve_points = 0;
  for (size_t c = 0; c < m.curves.size(); ++c) curve_points += samples(static_cast<Index>(c));
  double patch_points = 0, largest = 0;
  const PatchDef* largest_patch = nullptr;
  for (const auto& p : m.patches) {
    const double nu =
        p.grid ? (*p.grid)[0] : std::max(samples(p.curves[kEdgeV0]), samples(p.curves[kEdgeV1]));
    const double nv =
        p.grid ? (*p.grid)[1] : std::max(samples(p.curves[kEdgeU0]), samples(p.curves[kEdgeU1]));
    patch_points += nu * nv;
    if (p.grid && nu * nv > largest) {
      largest = nu * nv;
      largest_patch = &p;
    }
  }
  const Vec3 e = m.box.extent();
  const double side_points = 2 * (e.x + e.y) * e.z / (0.433 * h * h) / 2;
  const double surface_points = curve_points + patch_points + side_points;
  const double limit_p = m.bounds.max_points, limit_t = m.bounds.max_tets;
  const std::string raise_p =
      fmt::format("or raise mesh.max_points (now {}, up to {:g}) if this machine can take it",
                  count_text(limit_p), WorkBounds::kMaxCount);
  const std::string raise_t = fmt::format(
      "or raise mesh.max_tets (now {}, up to {:g}) if this machine can take it (TetGen needs about "
      "0.5 to 1 KiB per tet)",
      count_text(limit_t), WorkBounds::kMaxCount);
  if (largest_patch && largest > limit_p / 2) {
    error(largest_patch->where, fmt::format("patch '{}'", largest_patch->name),
          fmt::format(
              "grid [{}, {}] asks for {} grid points, above the bound of mesh.max_points / 2 = {}; use a "
              "coarser grid, {}",
              (*largest_patch->grid)[0], (*largest_patch->grid)[1], count_text(largest),
              count_text(limit_p / 2), raise_p));
    return;
  }
  if (surface_points > limit_p) {
    error(h_where, "mesh options",
          fmt::format(
              "{} implies about {} surface points ({} curve samples, {} patch grid points, {} points on "
              "the box sides), above the bound mesh.max_points = {}; raise target_edge_length, {}",
              h_what, count_text(surface_points), count_text(curve_points), count_text(patch_points),
              count_text(side_points), count_text(limit_p), raise_p));
    return;
  }
  // Wells: nodes along them, and the tets of the refinement around them (TetGen -m: the size grows
  // from s = well_size by g = well_growth per metre, h(r) = s + g r; the integral of
  // 2 pi r L dr / (v1 h(r)^3) around a line of length L is pi L / (v1 g^2 s) tets, v1 the regular
  // tet volume of edge 1; at most the box volume in tets of edge s).
  double well_length = 0;
  for (const auto& w : m.wells) well_length += w.curve ? w.curve->length() : polyline_length(w.polyline);
  const double spacing = m.well_spacing();
  const YAML::Node sp_node = option("well_spacing");
  if (!m.wells.empty() && well_length / spacing > limit_p) {
    error(sp_node.IsDefined() ? loc(sp_node) : h_where, "mesh options",
          fmt::format("well spacing {:g} m implies about {} nodes along {:.6g} m of wells, above the bound "
                      "mesh.max_points = {}; raise {}, {}",
                      spacing, count_text(well_length / spacing), well_length, count_text(limit_p),
                      sp_node.IsDefined() ? "well_spacing" : "target_edge_length", raise_p));
    return;
  }
  const double volume = e.x * e.y * e.z;
  if (m.mesh.tetgen.max_volume > 0 && volume / m.mesh.tetgen.max_volume > limit_t) {
    const YAML::Node t = option("tetgen");
    error(t.IsDefined() && t["max_volume"].IsDefined() ? loc(t["max_volume"]) : h_where,
          "mesh.tetgen options",
          fmt::format("max_volume {:g} m^3 in a box of {:.6g} m^3 asks for at least {} tets, above the bound "
                      "mesh.max_tets = {}; raise max_volume, {}",
                      m.mesh.tetgen.max_volume, volume, count_text(volume / m.mesh.tetgen.max_volume),
                      count_text(limit_t), raise_t));
    return;
  }
  // CGAL Mesh_3's cell_size bounds the circumradius r; a regular tet of circumradius r has edges
  // of 1.633 r.
  if (const double r = m.mesh.cgal.cell_size; r > 0 && volume / regular_tet_volume(1.633 * r) > limit_t) {
    const YAML::Node c = option("cgal");
    error(c.IsDefined() && c["cell_size"].IsDefined() ? loc(c["cell_size"]) : h_where, "mesh.cgal options",
          fmt::format("cell_size {:g} m in a box of {:.6g} m^3 implies about {} tets, above the bound "
                      "mesh.max_tets = {}; raise cell_size, {}",
                      r, volume, count_text(volume / regular_tet_volume(1.633 * r)), count_text(limit_t),
                      raise_t));
    return;
  }
  const double size = m.mesh.well_size > 0 ? m.mesh.well_size : spacing;
  if (!m.wells.empty() && size < h) {
    const double g = m.mesh.well_growth;
    const double v1 = regular_tet_volume(1.0);
    const double uniform = volume / (v1 * size * size * size);
    const double tets =
        g > 0 ? std::min(uniform, 3.14159265358979 * well_length / (v1 * g * g * size)) : uniform;
    if (tets > limit_t) {
      const YAML::Node s_node = option("well_size").IsDefined() ? option("well_size") : sp_node;
      error(s_node.IsDefined() ? loc(s_node) : h_where, "mesh options",
            fmt::format(
                "a mesh size of {:g} m at the wells (growing by well_growth {:g} per metre) implies about "
                "{} tets, above the bound mesh.max_tets = {}; raise {}, {}",
                size, g, count_text(tets), count_text(limit_t),
                option("well_size").IsDefined() ? "well_size" : "well_spacing", raise_t));
    }
  }
}

}  // namespace detail
}  // namespace sbrm
