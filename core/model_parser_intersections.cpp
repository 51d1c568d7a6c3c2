// The model reader's intersection rules: what happens where two patches cross with no curve drawn
// where they meet (meshing/intersections.hpp computes the curve and cuts the patches).

#include <fmt/format.h>

#include <algorithm>

#include "core/model_parser.hpp"

namespace sbrm::detail {

namespace {

std::vector<std::string> patch_names(const Model& m) {
  std::vector<std::string> names;
  for (const auto& p : m.patches) names.push_back(p.name);
  return names;
}

}  // namespace

// A rule's patch name: an existing patch, else an error with the nearest name.
std::optional<std::string> ModelReader::rule_patch(const YAML::Node& v, const std::string& obj,
                                                   const char* what, const Model& m) {
  auto s = text(v, obj, what);
  if (!s) return std::nullopt;
  const std::vector<std::string> names = patch_names(m);
  if (std::find(names.begin(), names.end(), *s) == names.end()) {
    const std::string near = nearest_name(*s, names);
    error(v, obj,
          fmt::format("patch '{}' does not exist{}; expected the name of a patch in 'patches'", *s,
                      near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near)));
    return std::nullopt;
  }
  return s;
}

// A list of patch names, each an existing patch, each once (else a located error, and false).
bool ModelReader::rule_patches(const YAML::Node& list, const std::string& obj, const char* what,
                               const Model& m, std::vector<std::string>& names) {
  bool ok = true;
  for (const auto& v : list) {
    auto a = rule_patch(v, obj, what, m);
    if (!a) {
      ok = false;
    } else if (std::find(names.begin(), names.end(), *a) != names.end()) {
      error(v, obj, fmt::format("{}: '{}' twice; expected each patch once", what, *a));
      ok = false;
    } else {
      names.push_back(*a);
    }
  }
  return ok;
}

// {cross: [A, B]}: both continue.
bool ModelReader::read_cross_rule(const YAML::Node& e, const std::string& obj, const Model& m,
                                  IntersectionRule& r) {
  r.kind = IntersectionRuleKind::Cross;
  const YAML::Node c = e["cross"];
  if (!c.IsSequence() || c.size() != 2) {
    error(c, obj, fmt::format("cross: expected the names of two patches [A, B], found {}", yaml_kind(c)));
    return false;
  }
  for (const char* key : {"surface", "keep"})
    if (e[key].IsDefined())
      error(e[key], obj, fmt::format("'{}' belongs to an ends_at rule, not to cross", key));
  auto a = rule_patch(c[0], obj, "cross", m), b = rule_patch(c[1], obj, "cross", m);
  if (!a || !b) return false;
  if (*a == *b) {
    error(c, obj, fmt::format("cross: '{}' twice; expected two different patches", *a));
    return false;
  }
  r.surface = *a;
  r.other = *b;
  return true;
}

// {surface: A, ends_at: B, keep: [x, y, z]}: A stops at B, on the side of the point.
bool ModelReader::read_ends_at_rule(const YAML::Node& e, const std::string& obj, const Model& m,
                                    IntersectionRule& r) {
  r.kind = IntersectionRuleKind::EndsAt;
  const YAML::Node sn = need(e, "surface", obj, "the patch that ends");
  const YAML::Node kn =
      need(e, "keep", obj, "a point [x, y, z] on the side of the other patch where the surface stays");
  if (!sn.IsDefined() || !kn.IsDefined()) return false;
  auto a = rule_patch(sn, obj, "surface", m), b = rule_patch(e["ends_at"], obj, "ends_at", m);
  auto keep = point(kn, obj, "keep");
  if (!a || !b || !keep) return false;
  if (*a == *b) {
    error(e["ends_at"], obj, fmt::format("'{}' cannot end at itself; expected another patch", *a));
    return false;
  }
  if (box_ok() && !m.box.contains(*keep, 0)) {
    error(kn, obj,
          fmt::format("keep {} is outside the box {}; expected a point inside it", fmt_point(*keep),
                      fmt_box(m.box)));
    return false;
  }
  r.surface = *a;
  r.other = *b;
  r.keep = *keep;
  return true;
}

// {surface: U, removes: above|below, of: [A, ...]}: each listed patch that crosses U ends there and
// keeps its part on the other side of U (an erosion surface: `removes: above`).
bool ModelReader::read_erosion_rule(const YAML::Node& e, const std::string& obj, const Model& m,
                                    std::vector<IntersectionRule>& implied) {
  const YAML::Node sn = need(e, "surface", obj, "the eroding patch");
  const YAML::Node of = need(e, "of", obj, "the list of patches it removes a part of");
  if (!sn.IsDefined() || !of.IsDefined()) return false;
  auto u = rule_patch(sn, obj, "surface", m);
  auto side = choice(e["removes"], obj, "removes", {"above", "below"});
  if (!u || !side) return false;
  if (!of.IsSequence() || of.size() == 0) {
    error(of, obj, fmt::format("of: expected a list of patch names, found {}", yaml_kind(of)));
    return false;
  }
  std::vector<std::string> names;
  bool ok = rule_patches(of, obj, "of", m, names);
  for (const std::string& a : names) {
    if (a == *u) {
      error(of, obj, fmt::format("'{}' cannot remove a part of itself", a));
      ok = false;
      continue;
    }
    IntersectionRule r;
    r.kind = IntersectionRuleKind::EndsAt;
    r.surface = a;
    r.other = *u;
    r.keep_side = *side == "above" ? KeepSide::Below : KeepSide::Above;
    r.implied = true;
    r.where = loc(e);
    implied.push_back(r);
  }
  return ok;
}

// {stratigraphic: [oldest, ..., youngest]}: where two of them cross, the younger erodes the older
// (the older ends at the younger and keeps its part below it), unless the pair has a rule of its own.
bool ModelReader::read_stratigraphic_rule(const YAML::Node& e, const std::string& obj, const Model& m,
                                          std::vector<IntersectionRule>& implied) {
  const YAML::Node list = e["stratigraphic"];
  if (!list.IsSequence() || list.size() < 2) {
    error(list, obj,
          fmt::format("stratigraphic: expected the names of at least two patches, oldest first, found {}",
                      yaml_kind(list)));
    return false;
  }
  for (const char* key : {"surface", "keep", "ends_at", "cross", "removes", "of"})
    if (e[key].IsDefined()) {
      error(e[key], obj, fmt::format("'{}' does not belong to a stratigraphic rule", key));
      return false;
    }
  std::vector<std::string> names;
  const bool ok = rule_patches(list, obj, "stratigraphic", m, names);
  for (size_t i = 0; i < names.size(); ++i)
    for (size_t j = i + 1; j < names.size(); ++j) {
      IntersectionRule r;
      r.kind = IntersectionRuleKind::EndsAt;
      r.surface = names[i];  // the older
      r.other = names[j];    // the younger, which erodes it
      r.keep_side = KeepSide::Below;
      r.implied = true;
      r.where = loc(e);
      implied.push_back(r);
    }
  return ok;
}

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
  std::vector<IntersectionRule> implied;
  for (size_t k = 0; k < n.size(); ++k) {
    const YAML::Node e = n[k];
    const std::string obj = fmt::format("intersection rule {}", k + 1);
    if (!check_map(e, obj, "a rule",
                   {"cross", "surface", "ends_at", "keep", "removes", "of", "stratigraphic", "description"}))
      continue;
    if (e["stratigraphic"].IsDefined()) {
      read_stratigraphic_rule(e, obj, m, implied);
      continue;
    }
    if (e["removes"].IsDefined() || e["of"].IsDefined()) {
      for (const char* key : {"cross", "ends_at", "keep"})
        if (e[key].IsDefined())
          error(e[key], obj, fmt::format("'{}' does not belong to a removes rule", key));
      read_erosion_rule(e, obj, m, implied);
      continue;
    }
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
    if (!(cross ? read_cross_rule(e, obj, m, r) : read_ends_at_rule(e, obj, m, r))) continue;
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
  // The erosion rules' pairs, where no rule of its own (or an earlier erosion rule) names the pair.
  for (const IntersectionRule& r : implied) {
    const bool named =
        std::any_of(m.intersection_rules.begin(), m.intersection_rules.end(), [&](const auto& q) {
          return (q.surface == r.surface && q.other == r.other) ||
                 (q.surface == r.other && q.other == r.surface);
        });
    if (!named) m.intersection_rules.push_back(r);
  }
}

}  // namespace sbrm::detail
