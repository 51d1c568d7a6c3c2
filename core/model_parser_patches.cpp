// The model reader's patches: Coons patches on four curves of the model, with a role and a grid.

#include <fmt/format.h>

#include "core/model_parser.hpp"

namespace sbrm::detail {

void ModelReader::read_patches(const YAML::Node& n, Model& m) {
  read_named_list(n, "patches", "patch",
                  [&](const YAML::Node& e, const std::string& name, const std::string& obj) {
                    read_patch(e, name, obj, m);
                  });
}

void ModelReader::read_patch(const YAML::Node& e, const std::string& name, const std::string& obj, Model& m) {
  if (!check_map(e, obj, "a patch", {"name", "description", "curves", "role", "grid", "on_surface"})) return;
  PatchDef pd;
  pd.name = name;
  pd.where = loc(e);
  bool ok = true;
  if (e["role"].IsDefined()) {
    auto r = choice(e["role"], obj, "role", {"top", "bottom", "horizon", "fault", "other"});
    if (r)
      pd.role = *parse_patch_role(*r);
    else
      ok = false;
  }
  if (e["grid"].IsDefined() && !read_patch_grid(e["grid"], obj, pd)) ok = false;
  const YAML::Node cn = need(e, "curves", obj, "its four curves [v=0, v=1, u=0, u=1]");
  if (!cn.IsDefined() || cn.IsNull()) return;
  if (!cn.IsSequence() || cn.size() != 4) {
    error(cn, obj,
          fmt::format("expected exactly four curve names [v=0, v=1, u=0, u=1], found {}", yaml_kind(cn)));
    return;
  }
  std::array<std::string, 4> names;
  const bool curves_ok = read_patch_curves(cn, obj, pd, names);
  if (!ok || !curves_ok) return;
  try {
    pd.patch = CoonsPatch({m.curves[pd.curves[0]].curve, m.curves[pd.curves[1]].curve,
                           m.curves[pd.curves[2]].curve, m.curves[pd.curves[3]].curve},
                          m.mesh.tolerance, {names[0], names[1], names[2], names[3]});
  } catch (const InvalidInput& ex) {
    error(cn, obj, ex.what());
    return;
  }
  if (e["on_surface"].IsDefined() && !read_on_surface(e["on_surface"], obj, m, pd)) return;
  m.patches.push_back(std::move(pd));
}

// on_surface: the four curves (v=0, v=1, u=0, u=1) of the surface the patch lies on, as sbrm build
// --write-model writes a part of a curved patch cut along an intersection (core/model.hpp
// PatchWithin): the patch's grid is then that surface's, not a Coons patch of its own curves.
bool ModelReader::read_on_surface(const YAML::Node& n, const std::string& obj, const Model& m, PatchDef& pd) {
  if (!n.IsSequence() || n.size() != 4) {
    error(
        n, obj,
        fmt::format("on_surface: expected the four curves [v=0, v=1, u=0, u=1] of the surface the patch lies "
                    "on, each {{degree, control_points, knots, weights}}, found {}",
                    yaml_kind(n)));
    return false;
  }
  std::array<NurbsCurve, 4> curves;
  for (int k = 0; k < 4; ++k) {
    const std::string what = fmt::format("{}, on_surface curve {}", obj, k + 1);
    if (!n[k].IsMap()) {
      error(n[k], what,
            fmt::format("expected a curve {{degree, control_points, ...}}, found {}", yaml_kind(n[k])));
      return false;
    }
    if (!check_map(n[k], what, "a curve", {"degree", "control_points", "weights", "knots"})) return false;
    std::string source;
    auto c = read_curve_body(n[k], what, source);
    if (!c) return false;
    curves[k] = *c;
  }
  try {
    const CoonsPatch surface(curves, m.mesh.tolerance);
    std::array<const NurbsCurve*, 4> edges;
    for (int k = 0; k < 4; ++k) edges[k] = &m.curves[pd.curves[k]].curve;
    pd.within = PatchWithin::by_projection(surface, edges, m.mesh.tolerance);
  } catch (const InvalidInput& ex) {
    error(n, obj, fmt::format("on_surface: {}", ex.what()));
    return false;
  }
  return true;
}

bool ModelReader::read_patch_grid(const YAML::Node& g, const std::string& obj, PatchDef& pd) {
  if (!g.IsSequence() || g.size() != 2) {
    error(g, obj,
          fmt::format("grid: expected [nu, nv], the numbers of grid points along u and v, found {}",
                      yaml_kind(g)));
    return false;
  }
  auto a = integer(g[0], obj, "grid nu"), b = integer(g[1], obj, "grid nv");
  if (a && b && *a >= 2 && *b >= 2) {
    pd.grid = std::array<int, 2>{*a, *b};
    return true;
  }
  if (a && b)
    error(g, obj, fmt::format("grid [{}, {}]: expected at least 2 points along u and along v", *a, *b));
  return false;
}

// The four curve names, each a curve of the model and each once.
bool ModelReader::read_patch_curves(const YAML::Node& cn, const std::string& obj, PatchDef& pd,
                                    std::array<std::string, 4>& names) {
  bool ok = true;
  for (int k = 0; k < 4; ++k) {
    auto s = text(cn[k], obj, "curve name");
    if (!s) {
      ok = false;
      continue;
    }
    names[k] = *s;
    for (int j = 0; j < k; ++j)
      if (names[j] == *s) {
        error(cn[k], obj, fmt::format("curve '{}' is used twice; a patch needs four different curves", *s));
        ok = false;
      }
    auto it = curve_index_.find(*s);
    if (it == curve_index_.end()) {
      const std::string near = nearest_name(*s, curve_names_);
      error(cn[k], obj,
            fmt::format("curve '{}' does not exist{}; expected the name of a curve in 'curves'", *s,
                        near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
      ok = false;
    } else if (it->second == kNone) {
      ok = false;  // its own error is reported already
    } else {
      pd.curves[k] = it->second;
    }
  }
  return ok;
}

}  // namespace sbrm::detail
