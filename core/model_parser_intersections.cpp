// The model reader's intersection rules: what happens where two patches cross with no curve drawn
// where they meet (meshing/intersections.hpp computes the curve and cuts the patches).

#include <fmt/format.h>

#include "core/model_parser.hpp"

namespace sbrm::detail {

namespace {

std::vector<std::string> patch_names(const Model& m) {
  std::vector<std::string> names;
  for (const auto& p : m.patches) names.push_back(p.name);
  return names;
}

}  // namespace

void ModelReader::read_intersections(const YAML::Node& n, Model& m) {
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsSequence()) {
    error(n, "intersections",
          fmt::format(
              "expected a list of rules ({{cross: [A, B]}} or {{surface: A, ends_at: B, keep: [x, y, z]}}), "
              "found {}",
              yaml_kind(n)));
    return;
  }
  const std::vector<std::string> names = patch_names(m);
  auto patch = [&](const YAML::Node& v, const std::string& obj,
                   const char* what) -> std::optional<std::string> {
    auto s = text(v, obj, what);
    if (!s) return std::nullopt;
    if (std::find(names.begin(), names.end(), *s) == names.end()) {
      const std::string near = nearest_name(*s, names);
      error(v, obj,
            fmt::format("patch '{}' does not exist{}; expected the name of a patch in 'patches'", *s,
                        near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
      return std::nullopt;
    }
    return s;
  };
  for (size_t k = 0; k < n.size(); ++k) {
    const YAML::Node e = n[k];
    const std::string obj = fmt::format("intersection rule {}", k + 1);
    if (!check_map(e, obj, "a rule", {"cross", "surface", "ends_at", "keep", "description"})) continue;
    IntersectionRule r;
    r.where = loc(e);
    const bool cross = e["cross"].IsDefined(), ends = e["ends_at"].IsDefined();
    if (cross == ends) {
      error(e, obj,
            cross ? "a rule is either {cross: [A, B]} or {surface: A, ends_at: B, keep: [x, y, z]}, not both"
                  : "expected {cross: [A, B]} (both surfaces continue through each other) or {surface: A, "
                    "ends_at: B, keep: [x, y, z]} (A ends at B and keeps its part on the side of the point)");
      continue;
    }
    if (cross) {
      r.kind = IntersectionRuleKind::Cross;
      const YAML::Node c = e["cross"];
      if (!c.IsSequence() || c.size() != 2) {
        error(c, obj, fmt::format("cross: expected the names of two patches [A, B], found {}", yaml_kind(c)));
        continue;
      }
      for (const char* key : {"surface", "keep"})
        if (e[key].IsDefined())
          error(e[key], obj, fmt::format("'{}' belongs to an ends_at rule, not to cross", key));
      auto a = patch(c[0], obj, "cross"), b = patch(c[1], obj, "cross");
      if (!a || !b) continue;
      if (*a == *b) {
        error(c, obj, fmt::format("cross: '{}' twice; expected two different patches", *a));
        continue;
      }
      r.surface = *a;
      r.other = *b;
    } else {
      r.kind = IntersectionRuleKind::EndsAt;
      const YAML::Node sn = need(e, "surface", obj, "the patch that ends");
      const YAML::Node kn =
          need(e, "keep", obj, "a point [x, y, z] on the side of the other patch where the surface stays");
      if (!sn.IsDefined() || !kn.IsDefined()) continue;
      auto a = patch(sn, obj, "surface"), b = patch(e["ends_at"], obj, "ends_at");
      auto keep = point(kn, obj, "keep");
      if (!a || !b || !keep) continue;
      if (*a == *b) {
        error(e["ends_at"], obj, fmt::format("'{}' cannot end at itself; expected another patch", *a));
        continue;
      }
      if (box_ok() && !m.box.contains(*keep, 0)) {
        error(kn, obj,
              fmt::format("keep {} is outside the box {}; expected a point inside it", fmt_point(*keep),
                          fmt_box(m.box)));
        continue;
      }
      r.surface = *a;
      r.other = *b;
      r.keep = *keep;
    }
    // One rule per pair.
    bool dup = false;
    for (const auto& q : m.intersection_rules)
      if ((q.surface == r.surface && q.other == r.other) || (q.surface == r.other && q.other == r.surface)) {
        error(e, obj,
              fmt::format(
                  "a second rule for '{}' and '{}' (the first is at line {}); expected one rule per pair",
                  r.surface, r.other, q.where.line));
        dup = true;
      }
    if (!dup) m.intersection_rules.push_back(r);
  }
}

}  // namespace sbrm::detail
