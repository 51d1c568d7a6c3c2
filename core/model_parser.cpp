// Model file reader: YAML (yaml-cpp) or JSON, validated with messages a geologist understands.
// Every problem is collected (not just the first) with file:line:column, the object and what was
// expected; unknown keys get the nearest valid key as a suggestion. This file: the top level, the
// box and the boundary surfaces; the sections are in model_parser_*.cpp (see model_parser.hpp).

#include "core/model_parser.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "core/box_sides.hpp"

namespace sbrm {
namespace detail {

std::string fmt_point(const Vec3& p) { return fmt::format("({:g}, {:g}, {:g})", p.x, p.y, p.z); }

std::string fmt_box(const BBox3& b) {
  return fmt::format("x [{:g}, {:g}], y [{:g}, {:g}], z [{:g}, {:g}]", b.min.x, b.max.x, b.min.y, b.max.y,
                     b.min.z, b.max.z);
}

Model ModelReader::parse(const YAML::Node& root) {
  Model m;
  m.file = file();
  if (!root.IsDefined() || root.IsNull()) {
    error(SourceLocation{file(), 0, 0}, "",
          "the file is empty; expected a model with at least the keys box, curves and patches "
          "(see data/README.md)");
    return m;
  }
  if (!check_map(
          root, "model", "a model",
          {"name", "description", "box", "curves", "patches", "regions", "wells", "mesh", "simulation"}))
    return m;
  if (root["name"].IsDefined())
    if (auto s = text(root["name"], "model", "name")) m.name = *s;
  if (root["description"].IsDefined() && root["description"].IsScalar())
    m.description = root["description"].Scalar();

  const YAML::Node box =
      need(root, "box", "model", "the box {x: [min, max], y: [min, max], z: [min, max]} in metres");
  if (box.IsDefined() && !box.IsNull()) read_box(box, m);

  if (root["mesh"].IsDefined()) read_mesh(root["mesh"], m.mesh);
  if (root["simulation"].IsDefined()) read_simulation(root["simulation"], m.simulation);

  read_curves(need(root, "curves", "model", "a list of named NURBS curves"), m);
  read_patches(need(root, "patches", "model", "a list of Coons patches, each on four curves"), m);
  read_regions(root["regions"], m);
  read_wells(root["wells"], m);
  check_boundary_surfaces(root, m);
  return m;
}

void ModelReader::read_box(const YAML::Node& n, Model& m) {
  const std::string obj = "box";
  if (!check_map(n, obj, "the box", {"x", "y", "z"})) return;
  static const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    const YAML::Node c = need(n, axes[k], obj, fmt::format("the {} range [min, max] in metres", axes[k]));
    if (!c.IsDefined() || c.IsNull()) continue;
    if (auto r = range(c, obj, fmt::format("{} range", axes[k]))) {
      m.box.min[k] = (*r)[0];
      m.box.max[k] = (*r)[1];
      box_axes_ok_[k] = true;
    }
  }
}

// Boundary surfaces named by the simulation options must exist: a side of the box or a patch.
void ModelReader::check_boundary_surfaces(const YAML::Node& root, const Model& m) {
  const std::vector<std::string> sides(kSideNames.begin(), kSideNames.end());
  std::vector<std::string> surfaces = sides;
  for (const auto& p : m.patches) surfaces.push_back(p.name);
  for (const char* key : {"inflow", "outlet"}) {
    const YAML::Node b = root["simulation"].IsDefined() ? root["simulation"][key] : YAML::Node();
    const std::string& name =
        std::string(key) == "inflow" ? m.simulation.inflow_surface : m.simulation.outlet_surface;
    if (name.empty() || side_index(name) ||
        std::any_of(m.patches.begin(), m.patches.end(), [&](const PatchDef& p) { return p.name == name; }))
      continue;
    const std::string near = nearest_name(name, surfaces);
    error(b["surface"], "simulation options",
          fmt::format("{} surface '{}' does not exist{}; expected a patch name or one of {}", key, name,
                      near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), join(sides)));
  }
}

}  // namespace detail

Model parse_model(const std::string& text, const std::string& file) {
  if (text.find('\0') != std::string::npos)
    throw InvalidInput({{{file, 0, 0}, "", "the file is binary, not a YAML or JSON model file"}});
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InvalidInput({{yaml_location(file, e.mark), "",
                         fmt::format("the file is not valid YAML or JSON: {}; expected a YAML mapping with "
                                     "the keys box, curves, patches (see data/README.md)",
                                     e.msg)}});
  }
  detail::ModelReader reader(file);
  return reader.run([&] { return reader.parse(root); });
}

Model read_model(const std::string& path) {
  const std::optional<std::string> text = read_text_file(path);
  if (!text)
    throw InvalidInput(
        {{{path, 0, 0}, "", "cannot open the model file (does it exist and is it readable?)"}});
  return parse_model(*text, path);
}

}  // namespace sbrm
