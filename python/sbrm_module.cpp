// The Python module `sbrm` (pybind11): the library's stages as Python objects,
// not the command line. Mesh data come back as numpy arrays over the C++
// vectors (no copy; read-only, each array keeping its owner alive); model
// errors become sbrm.ModelError with the file, line, column and object.

#include <fmt/format.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <yaml-cpp/yaml.h>

#include <memory>
#include <sstream>

#include "apps/report/json.hpp"
#include "apps/stages/meshers.hpp"
#include "apps/stages/pipeline.hpp"
#include "apps/stages/simulation.hpp"
#include "core/error.hpp"
#include "core/io/yaml_reader.hpp"
#include "core/model.hpp"
#include "core/quality.hpp"
#include "meshing/plc.hpp"
#include "solver/cvfem.hpp"
#include "solver/dual_mesh.hpp"

namespace py = pybind11;
using namespace sbrm;
using json = nlohmann::ordered_json;

static_assert(sizeof(Vec3) == 3 * sizeof(double),
              "Vec3 is three packed doubles (the arrays view them)");
static_assert(sizeof(std::array<Index, 4>) == 4 * sizeof(Index));

namespace {

// JSON (report.json's pieces) to Python objects, through the json module: one
// format, no drift.
py::object to_python(const json &j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// A read-only numpy view of `count` rows of `cols` values of type T starting at
// `data`, rows `row_stride` bytes apart, kept alive by `owner`.
template <class T>
py::array view(const void *data, size_t count, size_t cols, size_t row_stride,
               py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)},
      strides{static_cast<py::ssize_t>(row_stride)};
  if (cols > 0) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(T));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &=
      ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
template <class T>
py::array vec_view(const std::vector<T> &v, py::handle owner) {
  return view<T>(v.data(), v.size(), 0, sizeof(T), owner);
}
py::array points_view(const std::vector<Vec3> &v, py::handle owner) {
  return view<double>(v.data(), v.size(), 3, sizeof(Vec3), owner);
}
template <size_t N>
py::array index_view(const std::vector<std::array<Index, N>> &v,
                     py::handle owner) {
  return view<Index>(v.data(), v.size(), N, sizeof(std::array<Index, N>),
                     owner);
}

// ---- the model: its text (YAML or JSON), re-read after every change, so that
// every change meets the same validation (and the same located errors) as a
// file ------------------------------------------
struct PyModel {
  std::string text, file;
  Model model;
  PyModel(std::string t, std::string f)
      : text(std::move(t)), file(std::move(f)), model(parse_model(text, file)) {
  }
  PyModel(std::string t, std::string f, Model m)
      : text(std::move(t)), file(std::move(f)), model(std::move(m)) {}
};

std::string edited_name(const std::string &file) {
  return file.size() > 9 && file.substr(file.size() - 9) == " (edited)"
             ? file
             : file + " (edited)";
}

// Lists of numbers in flow style ([x, y, z]), so that the re-emitted text stays
// readable.
void flow_lists(YAML::Node n) {
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it)
      flow_lists(it->second);
  } else if (n.IsSequence()) {
    bool scalars = true;
    for (const auto &c : n)
      scalars = scalars && c.IsScalar();
    if (scalars)
      n.SetStyle(YAML::EmitterStyle::Flow);
    for (auto c : n)
      flow_lists(c);
  }
}

std::string emit(YAML::Node root) {
  flow_lists(root);
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

YAML::Node to_yaml(const py::handle &v) {
  if (py::isinstance<py::bool_>(v))
    return YAML::Node(v.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(v))
    return YAML::Node(std::to_string(v.cast<long long>()));
  if (py::isinstance<py::float_>(v)) {
    std::ostringstream s;
    s.precision(17);
    s << v.cast<double>();
    return YAML::Node(s.str());
  }
  if (py::isinstance<py::str>(v))
    return YAML::Node(v.cast<std::string>());
  if (py::isinstance<py::dict>(v)) {
    YAML::Node n(YAML::NodeType::Map);
    for (auto [k, x] : v.cast<py::dict>())
      n[py::str(k).cast<std::string>()] = to_yaml(x);
    return n;
  }
  if (py::hasattr(v, "tolist") && !py::isinstance<py::str>(v))
    return to_yaml(v.attr("tolist")());
  if (py::isinstance<py::sequence>(v)) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (auto x : v.cast<py::sequence>())
      n.push_back(to_yaml(x));
    return n;
  }
  throw py::type_error("cannot put a " +
                       py::str(py::type::of(v)).cast<std::string>() +
                       " into a model");
}

// Sets a dotted key ("mesh.tetgen.min_dihedral") in the model's YAML tree,
// creating mappings.
void set_dotted(YAML::Node root, const std::string &key,
                const YAML::Node &value) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');)
    parts.push_back(p);
  if (parts.empty())
    throw py::value_error("an empty key");
  YAML::Node cur = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = cur[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[parts[i]]);
    } else if (!next.IsMap()) {
      throw py::value_error("'" + parts[i] + "' of '" + key +
                            "' is not a mapping in the model");
    }
    cur.reset(next);
  }
  cur[parts.back()] = value;
}

// The changed model, validated; the PyModel changes only when the new text
// reads.
void reread(PyModel &pm, YAML::Node root) {
  std::string text = emit(root);
  const std::string file = edited_name(pm.file);
  Model m = parse_model(text, file);
  pm.text = std::move(text);
  pm.file = file;
  pm.model = std::move(m);
}

void set_option(PyModel &pm, const std::string &key, const py::handle &value) {
  YAML::Node root = YAML::Load(pm.text);
  set_dotted(root, key, to_yaml(value));
  reread(pm, root);
}

void set_control_points(PyModel &pm, const std::string &curve,
                        const py::handle &points) {
  YAML::Node root = YAML::Load(pm.text);
  YAML::Node curves = root["curves"];
  for (auto c : curves)
    if (c["name"] && c["name"].as<std::string>() == curve) {
      if (!c["control_points"])
        throw py::value_error("curve '" + curve +
                              "' is given by fit points, not control points");
      c["control_points"] = to_yaml(points);
      reread(pm, root);
      return;
    }
  throw py::key_error("no curve '" + curve + "' in the model");
}

// Mesh options as keyword arguments: the mesh-wide ones under mesh., the rest
// under mesh.<mesher>.
void apply_mesh_kwargs(PyModel &pm, const std::string &mesher,
                       const py::kwargs &kw) {
  static const char *top[] = {"target_edge_length",
                              "tolerance",
                              "min_wedge_angle",
                              "curve_sampling",
                              "improve",
                              "well_spacing",
                              "well_size",
                              "well_growth",
                              "max_points",
                              "max_tets"};
  if (kw.empty())
    return;
  YAML::Node root = YAML::Load(pm.text);
  for (auto [k, v] : kw) {
    const std::string key = py::str(k);
    const bool is_top =
        std::find_if(std::begin(top), std::end(top),
                     [&](const char *t) { return key == t; }) != std::end(top);
    set_dotted(root, is_top ? "mesh." + key : "mesh." + mesher + "." + key,
               to_yaml(v));
  }
  reread(pm, root);
}

// ---- the surface stages, the mesh, the simulation
// ---------------------------------------------------
struct PySurfaces {
  std::shared_ptr<const PyModel> model;
  app::SurfaceStages st;
  json timings;
};

struct PyMesh {
  std::shared_ptr<const PyModel> model;
  std::shared_ptr<const PySurfaces> surfaces;
  app::MeshStage ms;
  json timings;
  std::optional<app::Assessment> assessment;
  const app::Assessment &assess() {
    if (!assessment)
      assessment = app::assess(ms.run, ms.plc, model->model,
                               {.fidelity = ms.run.mesher == app::Mesher::Cgal,
                                .wrong_sign_edges = true});
    return *assessment;
  }
};

struct PyDual {
  DualMesh dual;
  std::vector<double> trans; // T_ij for an isotropic unit K
  std::vector<std::int8_t> wrong;
  std::vector<std::int8_t> tet_wrong; // wrong-sign edges per tet (0..6)
  WrongSignEdges counts;
};

struct PySimulation {
  app::SimulationRun run;
  json timings;
  std::vector<double> times;
  std::vector<std::vector<double>> sw, pressure;
};

std::shared_ptr<PySurfaces> surfaces_of(std::shared_ptr<const PyModel> m) {
  auto s = std::make_shared<PySurfaces>();
  s->model = std::move(m);
  py::gil_scoped_release nogil;
  s->st = app::surface_stages(s->model->model, s->timings);
  return s;
}

py::dict problem_dict(const PlcProblem &p, const Plc &plc) {
  py::dict d;
  d["kind"] = to_string(p.kind);
  d["message"] = p.message;
  d["where"] = py::make_tuple(p.where.x, p.where.y, p.where.z);
  py::list names;
  for (int s : p.surfaces)
    names.append(s >= 0 && static_cast<size_t>(s) < plc.surfaces.size()
                     ? plc.surfaces[s].name
                     : "?");
  d["surfaces"] = names;
  if (p.gap_m >= 0)
    d["gap_m"] = p.gap_m;
  return d;
}

py::object g_model_error, g_plc_error, g_meshing_error, g_error;

py::object make_model_error(const InvalidInput &e) {
  py::object exc = g_model_error(e.what());
  py::list problems;
  for (const Diagnostic &d : e.diagnostics()) {
    py::dict p;
    p["file"] = d.where.file;
    p["line"] = d.where.line;
    p["column"] = d.where.column;
    p["object"] = d.object;
    p["message"] = d.message;
    problems.append(p);
  }
  exc.attr("problems") = problems;
  const Diagnostic first =
      e.diagnostics().empty() ? Diagnostic{} : e.diagnostics().front();
  exc.attr("file") = first.where.file;
  exc.attr("line") = first.where.line;
  exc.attr("column") = first.where.column;
  exc.attr("object") = first.object;
  return exc;
}

void raise_plc_problems(const PySurfaces &s) {
  py::list problems;
  for (const auto &p : s.st.check.problems)
    problems.append(problem_dict(p, s.st.plc));
  const std::string first =
      s.st.check.problems.empty() ? "" : s.st.check.problems.front().message;
  py::object exc = g_plc_error(
      fmt::format("{}: the PLC check found {} problem(s), first: {}",
                  s.model->file, s.st.check.problems.size(), first));
  exc.attr("problems") = problems;
  PyErr_SetObject(g_plc_error.ptr(), exc.ptr());
  throw py::error_already_set();
}

std::shared_ptr<PyMesh> mesh_model(std::shared_ptr<const PyModel> model,
                                   const std::string &mesher_name,
                                   const py::kwargs &kw) {
  const app::Mesher mesher = app::parse_mesher(mesher_name);
  if (mesher == app::Mesher::Cgal && !app::cgal_mesh3_built())
    throw InvalidInput("mesher 'cgal': this sbrm was built without CGAL Mesh_3 "
                       "(-DSBRM_WITH_CGAL_MESH3=ON)");
  if (!kw.empty()) {
    auto changed = std::make_shared<PyModel>(*model);
    apply_mesh_kwargs(*changed, app::to_string(mesher), kw);
    model = changed;
  }
  auto s = surfaces_of(model);
  if (!s->st.check.ok())
    raise_plc_problems(*s);
  auto m = std::make_shared<PyMesh>();
  m->model = model;
  m->surfaces = s;
  {
    py::gil_scoped_release nogil;
    m->ms = app::mesh_stage(model->model, s->st, mesher, m->timings);
  }
  return m;
}

} // namespace

PYBIND11_MODULE(_sbrm, mod) {
  mod.doc() = "sbrm: surface-based reservoir models (NURBS curves -> Coons "
              "patches -> PLC -> TetGen/CGAL tets -> "
              "CVFEM waterflood), the library's stages from Python. Arrays are "
              "read-only numpy views of the C++ "
              "data (no copy); each keeps its owner alive.";
  g_error = py::reinterpret_borrow<py::object>(
      py::exception<sbrm::Error>(mod, "SbrmError", PyExc_RuntimeError).ptr());
  g_model_error = py::reinterpret_borrow<py::object>(
      py::exception<InvalidInput>(mod, "ModelError", PyExc_ValueError).ptr());
  g_plc_error = py::reinterpret_borrow<py::object>(
      py::exception<PlcProblem>(mod, "PlcCheckError", g_model_error.ptr())
          .ptr());
  g_meshing_error = py::reinterpret_borrow<py::object>(
      py::exception<MeshingFailed>(mod, "MeshingError", g_error.ptr()).ptr());
  mod.attr("ModelError").attr("__doc__") =
      "An invalid model: .problems is a list of dicts (file, line, column, "
      "object, message); .file, .line, "
      ".column and .object are the first problem's.";
  mod.attr("PlcCheckError").attr("__doc__") =
      "The model's PLC failed its exact check: .problems is a list of dicts "
      "(kind, message, where, "
      "surfaces).";
  mod.attr("MeshingError").attr("__doc__") =
      "The mesher failed: .kind, .code, .signal as in report.json's error.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p)
        std::rethrow_exception(p);
    } catch (const InvalidInput &e) {
      py::object exc = make_model_error(e);
      PyErr_SetObject(g_model_error.ptr(), exc.ptr());
    } catch (const MeshingFailed &e) {
      py::object exc = g_meshing_error(e.what());
      exc.attr("kind") = to_string(e.kind());
      exc.attr("code") = e.code();
      exc.attr("signal") = e.signal();
      PyErr_SetObject(g_meshing_error.ptr(), exc.ptr());
    } catch (const sbrm::Error &e) {
      PyErr_SetString(g_error.ptr(), e.what());
    }
  });

  // ---- Model
  // -------------------------------------------------------------------------------------
  py::class_<PyModel, std::shared_ptr<PyModel>>(
      mod, "Model",
      "A reservoir model (data/README.md's format), validated. Change "
      "it with set_control_points / set_option: the changed text is "
      "read again, with the same checks as a file.")
      .def_static(
          "from_text",
          [](const std::string &text, const std::string &file) {
            return std::make_shared<PyModel>(text, file);
          },
          py::arg("text"), py::arg("file") = "<text>",
          "A model from YAML or JSON text; `file` names it in errors.")
      .def_property_readonly("name",
                             [](const PyModel &m) { return m.model.name; })
      .def_property_readonly(
          "file", [](const PyModel &m) { return m.file; },
          "the file (or name) it was read from")
      .def_property_readonly(
          "text", [](const PyModel &m) { return m.text; },
          "the model's text as read")
      .def_property_readonly(
          "box",
          [](const PyModel &m) {
            const BBox3 &b = m.model.box;
            return py::make_tuple(py::make_tuple(b.min.x, b.max.x),
                                  py::make_tuple(b.min.y, b.max.y),
                                  py::make_tuple(b.min.z, b.max.z));
          },
          "((xmin, xmax), (ymin, ymax), (zmin, zmax)) [m]")
      .def_property_readonly(
          "curves",
          [](const PyModel &m) {
            std::vector<std::string> n;
            for (const auto &c : m.model.curves)
              n.push_back(c.name);
            return n;
          },
          "curve names")
      .def_property_readonly(
          "patches",
          [](const PyModel &m) {
            std::vector<std::string> n;
            for (const auto &c : m.model.patches)
              n.push_back(c.name);
            return n;
          },
          "patch names")
      .def_property_readonly(
          "regions",
          [](const PyModel &m) {
            std::vector<std::string> n;
            for (const auto &c : m.model.regions)
              n.push_back(c.name);
            return n;
          },
          "region names")
      .def_property_readonly(
          "wells",
          [](const PyModel &m) {
            std::vector<std::string> n;
            for (const auto &c : m.model.wells)
              n.push_back(c.name);
            return n;
          },
          "well names")
      .def_property_readonly(
          "edge_length", [](const PyModel &m) { return m.model.edge_length(); },
          "the target edge length in effect [m]")
      .def(
          "control_points",
          [](const PyModel &m, const std::string &name) {
            const Index c = m.model.find_curve(name);
            if (c == kNone)
              throw py::key_error("no curve '" + name + "' in the model");
            const auto &p = m.model.curves[c].curve.control_points();
            py::array_t<double> a(
                {static_cast<py::ssize_t>(p.size()), py::ssize_t{3}});
            auto w = a.mutable_unchecked<2>();
            for (size_t i = 0; i < p.size(); ++i)
              for (int k = 0; k < 3; ++k)
                w(static_cast<py::ssize_t>(i), k) = p[i][k];
            return a;
          },
          py::arg("curve"),
          "The curve's control points, an (n, 3) array (a copy: change them "
          "with set_control_points).")
      .def("set_control_points", &set_control_points, py::arg("curve"),
           py::arg("points"),
           "Replaces the curve's control points ((n, 3) array-like) and reads "
           "the model again; raises "
           "ModelError "
           "(the model unchanged) when the result is invalid.")
      .def("set_option", &set_option, py::arg("key"), py::arg("value"),
           "Sets a dotted key, e.g. set_option('mesh.target_edge_length', 25) "
           "or "
           "set_option('mesh.tetgen.min_dihedral', 12), and reads the model "
           "again (ModelError if invalid).")
      .def(
          "copy", [](const PyModel &m) { return std::make_shared<PyModel>(m); },
          "An independent copy.")
      .def("__repr__", [](const PyModel &m) {
        return fmt::format("<sbrm.Model '{}' from {}: {} curves, {} patches, "
                           "{} regions, {} wells>",
                           m.model.name, m.file, m.model.curves.size(),
                           m.model.patches.size(), m.model.regions.size(),
                           m.model.wells.size());
      });

  mod.def(
      "_read_model_file",
      [](const std::string &path) {
        Model m = read_model(path); // the file's own errors, located in it
        return std::make_shared<PyModel>(read_text_file(path).value_or(""),
                                         path, std::move(m));
      },
      py::arg("path"));

  // ---- Surfaces: sampling, surface mesh, PLC, check, geometry
  // --------------------------------------
  py::class_<PySurfaces, std::shared_ptr<PySurfaces>>(
      mod, "Surfaces",
      "The surface stages of a model: curve samples, the hybrid "
      "surface mesh, the PLC, its exact check and its geometry.")
      .def_property_readonly(
          "curve_points",
          [](py::object self) {
            const auto &s = self.cast<const PySurfaces &>();
            py::list l;
            for (const auto &c : s.st.sampling.curves)
              l.append(points_view(c.points, self));
            return l;
          },
          "per curve, its samples as an (n, 3) array")
      .def_property_readonly(
          "surface_points",
          [](py::object self) {
            return points_view(
                self.cast<const PySurfaces &>().st.surface.points, self);
          })
      .def_property_readonly(
          "surface_quads",
          [](py::object self) {
            return index_view(self.cast<const PySurfaces &>().st.surface.quads,
                              self);
          })
      .def_property_readonly(
          "surface_triangles",
          [](py::object self) {
            return index_view(self.cast<const PySurfaces &>().st.surface.tris,
                              self);
          })
      .def_property_readonly(
          "plc_points",
          [](py::object self) {
            return points_view(self.cast<const PySurfaces &>().st.plc.points,
                               self);
          },
          "(n, 3) [m]")
      .def_property_readonly(
          "plc_triangles",
          [](py::object self) {
            return index_view(self.cast<const PySurfaces &>().st.plc.triangles,
                              self);
          },
          "(t, 3) point indices")
      .def_property_readonly(
          "plc_triangle_surface",
          [](py::object self) {
            return vec_view(
                self.cast<const PySurfaces &>().st.plc.triangle_surface, self);
          },
          "surface id per PLC triangle")
      .def_property_readonly(
          "plc_triangle_regions",
          [](py::object self) {
            const auto &v =
                self.cast<const PySurfaces &>().st.plc.triangle_regions;
            return view<int>(v.data(), v.size(), 2, sizeof(std::array<int, 2>),
                             self);
          },
          "(t, 2): the region on the side the normal points to and on the "
          "other (-1 outside)")
      .def_property_readonly("surface_names",
                             [](const PySurfaces &s) {
                               std::vector<std::string> n;
                               for (const auto &x : s.st.plc.surfaces)
                                 n.push_back(x.name);
                               return n;
                             })
      .def_property_readonly(
          "region_names",
          [](const PySurfaces &s) { return s.st.plc.region_names; })
      .def_property_readonly(
          "region_volumes",
          [](const PySurfaces &s) { return s.st.plc.region_volume; },
          "the exact PLC region volumes [m^3] (divergence theorem)")
      .def_property_readonly(
          "check_ok", [](const PySurfaces &s) { return s.st.check.ok(); })
      .def_property_readonly(
          "problems",
          [](const PySurfaces &s) {
            py::list l;
            for (const auto &p : s.st.check.problems)
              l.append(problem_dict(p, s.st.plc));
            return l;
          },
          "the PLC check's problems, dicts with kind, message, where, surfaces "
          "(and gap_m)")
      .def_property_readonly(
          "dihedral_bound_deg",
          [](const PySurfaces &s) { return s.st.geometry.bound_deg(); },
          "the smallest junction wedge: no conforming mesh has a larger "
          "smallest dihedral angle")
      .def(
          "report",
          [](const PySurfaces &s) {
            py::dict d;
            d["plc"] = to_python(app::plc_json(s.st));
            d["geometry"] = to_python(app::geometry_json(s.st));
            d["timings"] = to_python(s.timings);
            return d;
          },
          "report.json's plc and geometry sections");

  // ---- Mesh
  // -------------------------------------------------------------------------------------
  py::class_<PyMesh, std::shared_ptr<PyMesh>>(
      mod, "Mesh",
      "A tet mesh of a model (TetGen, improved, or CGAL Mesh_3) with its "
      "quality. Arrays are read-only views of the C++ mesh.")
      .def_property_readonly(
          "mesher",
          [](const PyMesh &m) { return app::to_string(m.ms.run.mesher); })
      .def_property_readonly(
          "options", [](const PyMesh &m) { return m.ms.run.options; },
          "the mesher's switches or criteria")
      .def_property_readonly(
          "model",
          [](const PyMesh &m) {
            return std::const_pointer_cast<PyModel>(m.model);
          },
          "the model meshed (with the keyword options applied)")
      .def_property_readonly("surfaces",
                             [](const PyMesh &m) {
                               return std::const_pointer_cast<PySurfaces>(
                                   m.surfaces);
                             })
      .def_property_readonly(
          "points",
          [](py::object self) {
            return points_view(self.cast<const PyMesh &>().ms.run.mesh.points,
                               self);
          },
          "(n, 3) float64 [m]")
      .def_property_readonly(
          "tets",
          [](py::object self) {
            return index_view(self.cast<const PyMesh &>().ms.run.mesh.tets,
                              self);
          },
          "(m, 4) int32, positive orientation")
      .def_property_readonly(
          "tet_region",
          [](py::object self) {
            return vec_view(self.cast<const PyMesh &>().ms.run.mesh.tet_region,
                            self);
          },
          "(m,) int32 region index")
      .def_property_readonly(
          "faces",
          [](py::object self) {
            return index_view(self.cast<const PyMesh &>().ms.run.mesh.faces,
                              self);
          },
          "(f, 3) int32: faces on model surfaces")
      .def_property_readonly(
          "face_surface",
          [](py::object self) {
            return vec_view(
                self.cast<const PyMesh &>().ms.run.mesh.face_surface, self);
          })
      .def_property_readonly(
          "point_well",
          [](py::object self) {
            return vec_view(self.cast<const PyMesh &>().ms.run.mesh.point_well,
                            self);
          },
          "(n,) int32 well index, -1 where none")
      .def_property_readonly(
          "region_names",
          [](const PyMesh &m) { return m.ms.run.mesh.region_names; })
      .def_property_readonly(
          "surface_names",
          [](const PyMesh &m) { return m.ms.run.mesh.surface_names; })
      .def_property_readonly(
          "well_names",
          [](const PyMesh &m) { return m.ms.run.mesh.well_names; })
      .def_property_readonly(
          "seconds", [](const PyMesh &m) { return m.ms.run.seconds; },
          "the mesher's wall time [s]")
      .def_property_readonly(
          "aspect_ratio",
          [](py::object self) {
            auto &m = self.cast<PyMesh &>();
            const auto &t = m.assess().quality.tets;
            return view<double>(reinterpret_cast<const char *>(t.data()) +
                                    offsetof(TetQuality, aspect_ratio),
                                t.size(), 0, sizeof(TetQuality), self);
          },
          "(m,) TetGen's aspect ratio per tet (longest edge / smallest height)")
      .def_property_readonly(
          "radius_edge",
          [](py::object self) {
            auto &m = self.cast<PyMesh &>();
            const auto &t = m.assess().quality.tets;
            return view<double>(reinterpret_cast<const char *>(t.data()) +
                                    offsetof(TetQuality, radius_edge),
                                t.size(), 0, sizeof(TetQuality), self);
          },
          "(m,) circumradius / shortest edge per tet")
      .def_property_readonly(
          "volume",
          [](py::object self) {
            auto &m = self.cast<PyMesh &>();
            const auto &t = m.assess().quality.tets;
            return view<double>(reinterpret_cast<const char *>(t.data()) +
                                    offsetof(TetQuality, volume),
                                t.size(), 0, sizeof(TetQuality), self);
          },
          "(m,) tet volumes [m^3]")
      .def_property_readonly(
          "dihedral_deg",
          [](py::object self) {
            auto &m = self.cast<PyMesh &>();
            const auto &t = m.assess().quality.tets;
            return view<double>(reinterpret_cast<const char *>(t.data()) +
                                    offsetof(TetQuality, dihedral_deg),
                                t.size(), 6, sizeof(TetQuality), self);
          },
          "(m, 6) dihedral angles at the edges 01, 02, 03, 12, 13, 23 "
          "[degrees]")
      .def(
          "region_volumes",
          [](PyMesh &m) {
            const app::Assessment &a = m.assess();
            py::list l;
            for (size_t r = 0; r < a.quality.regions.size(); ++r) {
              py::dict d;
              d["name"] = a.quality.regions[r].name;
              d["tets"] = a.quality.regions[r].tets;
              d["volume"] = a.quality.regions[r].volume;
              d["exact_volume"] = a.exact_volume[r];
              d["volume_rel_error"] =
                  std::abs(a.quality.regions[r].volume - a.exact_volume[r]) /
                  a.exact_volume[r];
              l.append(d);
            }
            return l;
          },
          "per region: tets, mesh volume, the exact PLC volume and their "
          "relative difference")
      .def(
          "report",
          [](PyMesh &m) {
            const app::Assessment &a = m.assess();
            py::dict d;
            d["mesh"] = to_python(
                app::mesh_json(m.ms.run, a, m.model->model, m.ms.wells));
            d["quality"] = to_python(app::quality_json(a.quality));
            d["mesh_dual"] = to_python(app::dual_json(*a.dual));
            d["conformity"] = to_python(app::conformity_json(a, true));
            d["exactness"] = to_python(app::exactness_json(a));
            if (!a.fidelity.empty())
              d["surface_fidelity"] = to_python(
                  app::fidelity_json(a.fidelity, m.ms.run.facet_distance));
            d["timings"] = to_python(m.timings);
            return d;
          },
          "report.json's mesh, quality, mesh_dual, conformity and exactness "
          "sections (as sbrm mesh writes "
          "them)")
      .def(
          "dual",
          [](const PyMesh &m) {
            auto d = std::make_shared<PyDual>();
            const TetMesh &tm = m.ms.run.mesh;
            {
              py::gil_scoped_release nogil;
              d->dual = build_dual_mesh(tm);
              Permeability unit;
              unit.kh.assign(tm.tets.size(), 1.0);
              unit.kv.assign(tm.tets.size(), 1.0);
              d->trans = edge_transmissibility(tm, d->dual, unit);
              d->counts = count_wrong_sign_edges(tm, d->dual, d->trans);
              d->wrong.resize(d->trans.size());
              for (size_t e = 0; e < d->trans.size(); ++e)
                d->wrong[e] = d->trans[e] < 0;
              d->tet_wrong.assign(tm.tets.size(), 0);
              for (size_t t = 0; t < tm.tets.size(); ++t)
                for (Index e : d->dual.tet_edges[t])
                  d->tet_wrong[t] =
                      static_cast<std::int8_t>(d->tet_wrong[t] + d->wrong[e]);
            }
            return d;
          },
          "The median-dual mesh and the CVFEM coefficients for an isotropic "
          "unit permeability.")
      .def(
          "to_meshio",
          [](py::object self) {
            const auto &m = self.cast<const PyMesh &>();
            py::module_ meshio = py::module_::import("meshio");
            py::list cells;
            cells.append(
                py::make_tuple("tetra", index_view(m.ms.run.mesh.tets, self)));
            py::dict cell_data;
            py::list region;
            region.append(vec_view(m.ms.run.mesh.tet_region, self));
            cell_data["region"] = region;
            py::dict point_data;
            point_data["well_id"] = vec_view(m.ms.run.mesh.point_well, self);
            return meshio.attr("Mesh")(points_view(m.ms.run.mesh.points, self),
                                       cells,
                                       py::arg("point_data") = point_data,
                                       py::arg("cell_data") = cell_data);
          },
          "A meshio.Mesh of the tets (cell data 'region', point data "
          "'well_id'); its arrays view this mesh.")
      .def("__repr__", [](const PyMesh &m) {
        return fmt::format("<sbrm.Mesh {} of '{}': {} nodes, {} tets>",
                           app::label(m.ms.run.mesher), m.model->model.name,
                           m.ms.run.mesh.points.size(),
                           m.ms.run.mesh.tets.size());
      });

  py::class_<PyDual, std::shared_ptr<PyDual>>(
      mod, "DualMesh",
      "The median-dual control volumes of a mesh and its CVFEM coefficients "
      "(isotropic unit K).")
      .def_property_readonly(
          "edges",
          [](py::object self) {
            return index_view(self.cast<const PyDual &>().dual.edges, self);
          },
          "(e, 2) node pairs, first < second")
      .def_property_readonly(
          "edge_area",
          [](py::object self) {
            return points_view(self.cast<const PyDual &>().dual.edge_area,
                               self);
          },
          "(e, 3) dual-face vector areas [m^2]")
      .def_property_readonly(
          "cv_volume",
          [](py::object self) {
            return vec_view(self.cast<const PyDual &>().dual.cv_volume, self);
          },
          "(n,) control volumes [m^3]")
      .def_property_readonly(
          "transmissibility",
          [](py::object self) {
            return vec_view(self.cast<const PyDual &>().trans, self);
          },
          "(e,) T_ij; negative on a wrong-sign edge")
      .def_property_readonly(
          "wrong_sign",
          [](py::object self) {
            return vec_view(self.cast<const PyDual &>().wrong, self);
          },
          "(e,) int8, 1 on a wrong-sign edge")
      .def_property_readonly(
          "tet_wrong_sign_edges",
          [](py::object self) {
            return vec_view(self.cast<const PyDual &>().tet_wrong, self);
          },
          "(m,) int8: wrong-sign edges of each tet (0..6)")
      .def_property_readonly(
          "wrong_sign_edges", [](const PyDual &d) { return d.counts.total; },
          "the count report.json gives (mesh_dual.wrong_sign_edges)");

  // ---- Simulation
  // -----------------------------------------------------------------------------------
  py::class_<PySimulation, std::shared_ptr<PySimulation>>(
      mod, "Simulation",
      "A CVFEM/IMPES waterflood on a mesh and its time series.")
      .def_property_readonly(
          "times", [](const PySimulation &s) { return s.times; },
          "the output times [s] (0 first)")
      .def_property_readonly(
          "sw",
          [](py::object self) {
            py::list l;
            for (const auto &v : self.cast<const PySimulation &>().sw)
              l.append(vec_view(v, self));
            return l;
          },
          "per output time, the water saturation per node")
      .def_property_readonly(
          "pressure",
          [](py::object self) {
            py::list l;
            for (const auto &v : self.cast<const PySimulation &>().pressure)
              l.append(vec_view(v, self));
            return l;
          },
          "per output time, the pressure per node [Pa]")
      .def_property_readonly(
          "final_sw",
          [](py::object self) {
            return vec_view(self.cast<const PySimulation &>().run.result.sw,
                            self);
          })
      .def_property_readonly(
          "final_pressure",
          [](py::object self) {
            return vec_view(
                self.cast<const PySimulation &>().run.result.pressure, self);
          },
          "[Pa]")
      .def_property_readonly(
          "cv_volume",
          [](py::object self) {
            return vec_view(
                self.cast<const PySimulation &>().run.dual.cv_volume, self);
          })
      .def(
          "production",
          [](const PySimulation &s) {
            // Per report time (the times after 0): the wells' and the field's
            // rates and volumes.
            const auto &pr = s.run.result.production;
            auto column =
                [&](const std::function<double(const ProductionReport &)> &f) {
                  std::vector<double> v;
                  for (const auto &r : pr)
                    v.push_back(f(r));
                  return py::array_t<double>(static_cast<py::ssize_t>(v.size()),
                                             v.data());
                };
            auto series = [&](const std::function<const WellReport &(
                                  const ProductionReport &)> &x) {
              py::dict d;
              d["bhp_bar"] = column(
                  [&](const ProductionReport &r) { return x(r).bhp / 1e5; });
              d["water_rate_sm3_per_day"] =
                  column([&](const ProductionReport &r) {
                    return x(r).water_rate * 86400;
                  });
              d["oil_rate_sm3_per_day"] =
                  column([&](const ProductionReport &r) {
                    return x(r).oil_rate * 86400;
                  });
              d["water_injection_rate_sm3_per_day"] =
                  column([&](const ProductionReport &r) {
                    return x(r).injection_rate * 86400;
                  });
              d["water_cut"] = column(
                  [&](const ProductionReport &r) { return x(r).water_cut; });
              d["cum_water_sm3"] = column(
                  [&](const ProductionReport &r) { return x(r).cum_water; });
              d["cum_oil_sm3"] = column(
                  [&](const ProductionReport &r) { return x(r).cum_oil; });
              d["cum_water_injected_sm3"] = column(
                  [&](const ProductionReport &r) { return x(r).cum_injected; });
              return d;
            };
            py::dict out, wells;
            out["time_s"] =
                column([](const ProductionReport &r) { return r.time; });
            for (size_t w = 0; w < s.run.result.wells.size(); ++w)
              wells[py::str(s.run.result.wells[w].name)] =
                  series([w](const ProductionReport &r) -> const WellReport & {
                    return r.wells[w];
                  });
            out["wells"] = wells;
            out["field"] =
                series([](const ProductionReport &r) -> const WellReport & {
                  return r.field;
                });
            return out;
          },
          "the production curves at the report times (as OUT/production.csv): "
          "{'time_s': array, 'wells': "
          "{name: {column: array}}, 'field': {column: array}}, rates in "
          "sm3/day, volumes in sm3, BHP in bar")
      .def(
          "report",
          [](const PySimulation &s) {
            json j = s.run.report;
            py::dict d;
            d["dual"] = to_python(j["dual"]);
            j.erase("dual");
            d["simulation"] = to_python(j);
            d["timings"] = to_python(s.timings);
            return d;
          },
          "report.json's simulation and dual sections");

  mod.def(
      "surfaces", [](std::shared_ptr<PyModel> m) { return surfaces_of(m); },
      py::arg("model"),
      "Samples the curves, builds the surface mesh and the PLC and checks it "
      "exactly (problems as objects: "
      "Surfaces.problems; nothing raised).");
  mod.def("mesh", &mesh_model, py::arg("model"), py::arg("mesher") = "tetgen",
          "Meshes the model with 'tetgen' (then the improvement stage, unless "
          "improve=False) or 'cgal'. Keyword "
          "arguments are mesh options: target_edge_length, tolerance, improve, "
          "well_spacing, ... go to mesh.*, "
          "any other to mesh.<mesher>.* (tetgen: min_dihedral, radius_edge, "
          "max_volume, keep_surface, ...; cgal: "
          "facet_size, cell_size, facet_distance, seed, ...). Raises "
          "PlcCheckError when the PLC fails its "
          "check.");
  mod.def(
      "simulate",
      [](std::shared_ptr<PyMesh> mesh) {
        auto s = std::make_shared<PySimulation>();
        const std::vector<std::vector<Index>> &wells = mesh->ms.run.well_nodes;
        const Model &model = mesh->model->model;
        const TetMesh &tm = mesh->ms.run.mesh;
        py::gil_scoped_release nogil;
        s->run = app::prepare_simulation(model, tm, wells, s->timings);
        app::run_simulation(s->run, model, tm, s->timings,
                            [&](const FlowSnapshot &snap) {
                              s->times.push_back(snap.time);
                              s->sw.push_back(*snap.sw);
                              s->pressure.push_back(*snap.pressure);
                            });
        return s;
      },
      py::arg("mesh"),
      "Runs the model's waterflood (simulation.end_time must be set) on the "
      "mesh: the snapshots at the "
      "output "
      "times and the final state.");
  mod.attr("__version__") = SBRM_VERSION;
  mod.attr("cgal_mesh3") = app::cgal_mesh3_built();
}
