// sbrm.Model: a model kept as its text (YAML or JSON) and read again after every change.

#include "python/bindings.hpp"

namespace sbrm::python {

std::string edited_name(const std::string& file) {
  return file.size() > 9 && file.substr(file.size() - 9) == " (edited)" ? file : file + " (edited)";
}

// Lists of numbers in flow style ([x, y, z]), so that the re-emitted text stays readable.
void flow_lists(YAML::Node n) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) flow_lists(it->second);
  } else if (n.IsSequence()) {
    bool scalars = true;
    for (const auto& c : n) scalars = scalars && c.IsScalar();
    if (scalars) n.SetStyle(YAML::EmitterStyle::Flow);
    for (auto c : n) flow_lists(c);
  }
}

std::string emit(YAML::Node root) {
  flow_lists(root);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

// A Python value as a YAML node: numbers, strings, lists and dicts, at most kMaxDepth levels deep
// (a list that contains itself recursed until the stack ran out) and kMaxNodes values in all;
// an integer beyond 64 bits is an OverflowError. `what` names the option in every message.
constexpr int kMaxDepth = 64;
constexpr std::size_t kMaxNodes = 10'000'000;

YAML::Node to_yaml(const py::handle& v, const std::string& what, int depth, std::size_t& nodes) {
  if (depth > kMaxDepth)
    throw py::value_error(
        fmt::format("{}: the value is nested deeper than {} levels (a list or dict that contains "
                    "itself?); expected numbers, strings, lists and dicts",
                    what, kMaxDepth));
  if (++nodes > kMaxNodes)
    throw py::value_error(
        fmt::format("{}: the value has more than {} numbers, strings, lists and dicts", what, kMaxNodes));
  if (py::isinstance<py::bool_>(v)) return YAML::Node(v.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(v)) {
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(v.ptr(), &overflow);
    if (overflow != 0 || (x == -1 && PyErr_Occurred())) {
      PyErr_Clear();
      PyErr_SetString(
          PyExc_OverflowError,
          fmt::format("{}: the integer {} does not fit in 64 bits; expected a number sbrm can read", what,
                      py::str(v).cast<std::string>().substr(0, 40))
              .c_str());
      throw py::error_already_set();
    }
    return YAML::Node(std::to_string(x));
  }
  if (py::isinstance<py::float_>(v)) {
    std::ostringstream s;
    s.precision(17);
    s << v.cast<double>();
    return YAML::Node(s.str());
  }
  if (py::isinstance<py::str>(v)) return YAML::Node(v.cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    YAML::Node n(YAML::NodeType::Map);
    for (auto [k, x] : v.cast<py::dict>())
      n[py::str(k).cast<std::string>()] = to_yaml(x, what, depth + 1, nodes);
    return n;
  }
  if (py::hasattr(v, "tolist") && !py::isinstance<py::str>(v))
    return to_yaml(v.attr("tolist")(), what, depth + 1, nodes);
  if (py::isinstance<py::sequence>(v)) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (auto x : v.cast<py::sequence>()) n.push_back(to_yaml(x, what, depth + 1, nodes));
    return n;
  }
  throw py::type_error(
      fmt::format("{}: cannot put a {} into a model", what, py::str(py::type::of(v)).cast<std::string>()));
}

YAML::Node to_yaml(const py::handle& v, const std::string& what) {
  std::size_t nodes = 0;
  return to_yaml(v, what, 0, nodes);
}

// Sets a dotted key ("mesh.tetgen.min_dihedral") in the model's YAML tree, creating mappings.
void set_dotted(YAML::Node root, const std::string& key, const YAML::Node& value) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  if (parts.empty()) throw py::value_error("an empty key");
  YAML::Node cur = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[parts[i]]);
    } else if (!next.IsMap()) {
      throw py::value_error("'" + parts[i] + "' of '" + key + "' is not a mapping in the model");
    }
    cur.reset(next);
  }
  cur[parts.back()] = value;
}

// The changed model, validated; the PyModel changes only when the new text reads.
void reread(PyModel& pm, YAML::Node root) {
  std::string text = emit(root);
  const std::string file = edited_name(pm.file);
  Model m = app::resolved(parse_model(text, file));
  pm.text = std::move(text);
  pm.file = file;
  pm.model = std::move(m);
}

void set_option(PyModel& pm, const std::string& key, const py::handle& value) {
  YAML::Node root = YAML::Load(pm.text);
  set_dotted(root, key, to_yaml(value, "option '" + key + "'"));
  reread(pm, root);
}

void set_control_points(PyModel& pm, const std::string& curve, const py::handle& points) {
  YAML::Node root = YAML::Load(pm.text);
  YAML::Node curves = root["curves"];
  for (auto c : curves)
    if (c["name"] && c["name"].as<std::string>() == curve) {
      if (!c["control_points"])
        throw py::value_error("curve '" + curve + "' is given by fit points, not control points");
      c["control_points"] = to_yaml(points, "control points of curve '" + curve + "'");
      reread(pm, root);
      return;
    }
  throw py::key_error("no curve '" + curve + "' in the model");
}

// Mesh options as keyword arguments: the mesh-wide ones under mesh., the rest under mesh.<mesher>.
void apply_mesh_kwargs(PyModel& pm, const std::string& mesher, const py::kwargs& kw) {
  static const char* top[] = {
      "target_edge_length", "tolerance", "min_wedge_angle", "curve_sampling", "improve",
      "well_spacing",       "well_size", "well_growth",     "max_points",     "max_tets"};
  if (kw.empty()) return;
  YAML::Node root = YAML::Load(pm.text);
  for (auto [k, v] : kw) {
    const std::string key = py::str(k);
    const bool is_top = std::find_if(std::begin(top), std::end(top),
                                     [&](const char* t) { return key == t; }) != std::end(top);
    const std::string dotted = is_top ? "mesh." + key : "mesh." + mesher + "." + key;
    set_dotted(root, dotted, to_yaml(v, "option '" + dotted + "'"));
  }
  reread(pm, root);
}

void init_model(py::module_& mod) {
  // ---- Model -------------------------------------------------------------------------------------
  py::class_<PyModel, std::shared_ptr<PyModel>>(
      mod, "Model",
      "A reservoir model (data/README.md's format), validated. Change "
      "it with set_control_points / set_option: the changed text is "
      "read again, with the same checks as a file.")
      .def_static(
          "from_text",
          [](const std::string& text, const std::string& file) {
            return std::make_shared<PyModel>(text, file);
          },
          py::arg("text"), py::arg("file") = "<text>",
          "A model from YAML or JSON text; `file` names it in errors.")
      .def_property_readonly("name", [](const PyModel& m) { return m.model.name; })
      .def_property_readonly(
          "file", [](const PyModel& m) { return m.file; }, "the file (or name) it was read from")
      .def_property_readonly(
          "text", [](const PyModel& m) { return m.text; }, "the model's text as read")
      .def_property_readonly(
          "box",
          [](const PyModel& m) {
            const BBox3& b = m.model.box;
            return py::make_tuple(py::make_tuple(b.min.x, b.max.x), py::make_tuple(b.min.y, b.max.y),
                                  py::make_tuple(b.min.z, b.max.z));
          },
          "((xmin, xmax), (ymin, ymax), (zmin, zmax)) [m]")
      .def_property_readonly(
          "curves",
          [](const PyModel& m) {
            std::vector<std::string> n;
            for (const auto& c : m.model.curves) n.push_back(c.name);
            return n;
          },
          "curve names")
      .def_property_readonly(
          "patches",
          [](const PyModel& m) {
            std::vector<std::string> n;
            for (const auto& c : m.model.patches) n.push_back(c.name);
            return n;
          },
          "patch names")
      .def_property_readonly(
          "regions",
          [](const PyModel& m) {
            std::vector<std::string> n;
            for (const auto& c : m.model.regions) n.push_back(c.name);
            return n;
          },
          "region names")
      .def_property_readonly(
          "wells",
          [](const PyModel& m) {
            std::vector<std::string> n;
            for (const auto& c : m.model.wells) n.push_back(c.name);
            return n;
          },
          "well names")
      .def_property_readonly(
          "edge_length", [](const PyModel& m) { return m.model.edge_length(); },
          "the target edge length in effect [m]")
      .def(
          "control_points",
          [](const PyModel& m, const std::string& name) {
            const Index c = m.model.find_curve(name);
            if (c == kNone) throw py::key_error("no curve '" + name + "' in the model");
            const auto& p = m.model.curves[c].curve.control_points();
            py::array_t<double> a({static_cast<py::ssize_t>(p.size()), py::ssize_t{3}});
            auto w = a.mutable_unchecked<2>();
            for (size_t i = 0; i < p.size(); ++i)
              for (int k = 0; k < 3; ++k) w(static_cast<py::ssize_t>(i), k) = p[i][k];
            return a;
          },
          py::arg("curve"),
          "The curve's control points, an (n, 3) array (a copy: change them with set_control_points).")
      .def("set_control_points", &set_control_points, py::arg("curve"), py::arg("points"),
           "Replaces the curve's control points ((n, 3) array-like) and reads the model again; raises "
           "ModelError "
           "(the model unchanged) when the result is invalid.")
      .def("set_option", &set_option, py::arg("key"), py::arg("value"),
           "Sets a dotted key, e.g. set_option('mesh.target_edge_length', 25) or "
           "set_option('mesh.tetgen.min_dihedral', 12), and reads the model again (ModelError if invalid).")
      .def(
          "copy", [](const PyModel& m) { return std::make_shared<PyModel>(m); }, "An independent copy.")
      .def("__repr__", [](const PyModel& m) {
        return fmt::format("<sbrm.Model '{}' from {}: {} curves, {} patches, {} regions, {} wells>",
                           m.model.name, m.file, m.model.curves.size(), m.model.patches.size(),
                           m.model.regions.size(), m.model.wells.size());
      });

  mod.def(
      "_read_model_file",
      [](const std::string& path) {
        Model m = app::load_model(path);  // the file's own errors, located in it
        return std::make_shared<PyModel>(read_text_file(path).value_or(""), path, std::move(m));
      },
      py::arg("path"));
}

}  // namespace sbrm::python
