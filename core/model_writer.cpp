#include "core/model_writer.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <map>

namespace sbrm {
namespace {

// The shortest text that reads back to the same double.
YAML::Node number(double v) { return YAML::Node(fmt::format("{}", v)); }

YAML::Node point(const Vec3& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int k = 0; k < 3; ++k) n.push_back(number(p[k]));
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

std::map<std::string, YAML::Node> by_name(const YAML::Node& list) {
  std::map<std::string, YAML::Node> out;
  if (!list.IsSequence()) return out;
  for (const auto& e : list)
    if (e.IsMap() && e["name"] && e["name"].IsScalar()) out.emplace(e["name"].Scalar(), e);
  return out;
}

// degree, control_points, and the knots and weights where they are not the defaults.
void write_curve_body(const NurbsCurve& c, YAML::Node& n) {
  n["degree"] = c.degree();
  YAML::Node cps(YAML::NodeType::Sequence);
  for (const Vec3& p : c.control_points()) cps.push_back(point(p));
  n["control_points"] = cps;
  if (c.is_rational()) {
    YAML::Node w(YAML::NodeType::Sequence);
    for (double x : c.weights()) w.push_back(number(x));
    w.SetStyle(YAML::EmitterStyle::Flow);
    n["weights"] = w;
  }
  if (c.knots() != NurbsCurve::clamped_uniform_knots(c.degree(), c.num_control_points())) {
    YAML::Node k(YAML::NodeType::Sequence);
    for (double u : c.knots()) k.push_back(number(u));
    k.SetStyle(YAML::EmitterStyle::Flow);
    n["knots"] = k;
  }
}

YAML::Node curve_node(const CurveDef& c) {
  YAML::Node n(YAML::NodeType::Map);
  n["name"] = c.name;
  n["description"] = c.source == "derived:intersection"
                         ? "derived by sbrm: where two patches cross (intersections)"
                         : "derived by sbrm: a part of a model curve, cut where an intersection curve ends";
  write_curve_body(c.curve, n);
  return n;
}

YAML::Node patch_node(const Model& m, const PatchDef& p) {
  YAML::Node n(YAML::NodeType::Map);
  n["name"] = p.name;
  if (p.role != PatchRole::Unspecified) n["role"] = to_string(p.role);
  YAML::Node cs(YAML::NodeType::Sequence);
  for (Index c : p.curves) cs.push_back(m.curves[c].name);
  cs.SetStyle(YAML::EmitterStyle::Flow);
  n["curves"] = cs;
  n["description"] = "cut by sbrm from patch '" + p.origin + "' along an intersection curve";
  if (p.within) {  // a part of a curved patch: the surface it lies on, as that patch's four curves
    YAML::Node s(YAML::NodeType::Sequence);
    for (int e = 0; e < 4; ++e) {
      YAML::Node c(YAML::NodeType::Map);
      write_curve_body(p.within->surface.curve(e), c);
      s.push_back(c);
    }
    n["on_surface"] = s;
  }
  return n;
}

}  // namespace

std::string resolved_model_yaml(const Model& m, const std::string& original_text) {
  const YAML::Node original = YAML::Load(original_text);
  const auto curves = by_name(original["curves"]), patches = by_name(original["patches"]);
  YAML::Node root(YAML::NodeType::Map);
  for (auto it = original.begin(); it != original.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (key == "intersections") continue;
    if (key == "curves") {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const CurveDef& c : m.curves) {
        const auto o = curves.find(c.name);
        list.push_back(o != curves.end() && c.source.rfind("derived:", 0) != 0 ? o->second : curve_node(c));
      }
      root["curves"] = list;
    } else if (key == "patches") {
      YAML::Node list(YAML::NodeType::Sequence);
      for (const PatchDef& p : m.patches) {
        const auto o = patches.find(p.name);
        list.push_back(p.origin.empty() && o != patches.end() ? o->second : patch_node(m, p));
      }
      root["patches"] = list;
    } else {
      root[key] = it->second;
    }
  }
  YAML::Emitter out;
  out << YAML::Comment(
      fmt::format("{}: written by sbrm build --write-model: the crossings of its patches "
                  "resolved into explicit curves and patches",
                  m.file));
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace sbrm
