#pragma once
/// \file bindings.hpp
/// What the files of the Python module `sbrm` share: the Python-side objects (a model kept as text,
/// the surface stages, a mesh, its dual, a simulation), the numpy views over C++ vectors, the
/// exception types, and one init_<area>(py::module_&) per file (the pybind11 convention):
/// bind_model.cpp, bind_surfaces.cpp, bind_mesh.cpp, bind_simulation.cpp; module.cpp calls them.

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

namespace sbrm::python {

namespace py = pybind11;
using json = nlohmann::ordered_json;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 is three packed doubles (the arrays view them)");
static_assert(sizeof(std::array<Index, 4>) == 4 * sizeof(Index));

// JSON (report.json's pieces) to Python objects, through the json module: one format, no drift.
inline py::object to_python(const json& j) { return py::module_::import("json").attr("loads")(j.dump()); }

// A read-only numpy view of `count` rows of `cols` values of type T starting at `data`, rows `row_stride`
// bytes apart, kept alive by `owner`.
template <class T>
py::array view(const void* data, size_t count, size_t cols, size_t row_stride, py::handle owner) {
  std::vector<py::ssize_t> shape{static_cast<py::ssize_t>(count)},
      strides{static_cast<py::ssize_t>(row_stride)};
  if (cols > 0) {
    shape.push_back(static_cast<py::ssize_t>(cols));
    strides.push_back(sizeof(T));
  }
  py::array a(py::dtype::of<T>(), shape, strides, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}
template <class T>
py::array vec_view(const std::vector<T>& v, py::handle owner) {
  return view<T>(v.data(), v.size(), 0, sizeof(T), owner);
}
inline py::array points_view(const std::vector<Vec3>& v, py::handle owner) {
  return view<double>(v.data(), v.size(), 3, sizeof(Vec3), owner);
}
template <size_t N>
py::array index_view(const std::vector<std::array<Index, N>>& v, py::handle owner) {
  return view<Index>(v.data(), v.size(), N, sizeof(std::array<Index, N>), owner);
}

// ---- the model: its text (YAML or JSON), re-read after every change, so that every change meets the
// same validation (and the same located errors) as a file ------------------------------------------
struct PyModel {
  std::string text, file;
  Model model;
  PyModel(std::string t, std::string f)
      : text(std::move(t)), file(std::move(f)), model(app::resolved(parse_model(text, file))) {}
  PyModel(std::string t, std::string f, Model m)
      : text(std::move(t)), file(std::move(f)), model(std::move(m)) {}
};

// ---- the surface stages, the mesh, the simulation ---------------------------------------------------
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
  const app::Assessment& assess() {
    if (!assessment)
      assessment = app::assess(ms.run, ms.plc, model->model,
                               {.fidelity = ms.run.mesher == app::Mesher::Cgal, .wrong_sign_edges = true});
    return *assessment;
  }
};

struct PyDual {
  DualMesh dual;
  std::vector<double> trans;  // T_ij for an isotropic unit K
  std::vector<std::int8_t> wrong;
  std::vector<std::int8_t> tet_wrong;  // wrong-sign edges per tet (0..6)
  WrongSignEdges counts;
};

struct PySimulation {
  app::SimulationRun run;
  json timings;
  std::vector<double> times;
  std::vector<std::vector<double>> sw, pressure;
};

// Model edits (bind_model.cpp): each re-reads the changed text, so it meets the parser's checks.
void set_option(PyModel& pm, const std::string& key, const py::handle& value);
void set_control_points(PyModel& pm, const std::string& curve, const py::handle& points);
void apply_mesh_kwargs(PyModel& pm, const std::string& mesher, const py::kwargs& kw);

// The stages (bind_surfaces.cpp, bind_mesh.cpp).
std::shared_ptr<PySurfaces> surfaces_of(std::shared_ptr<const PyModel> m);
py::dict problem_dict(const PlcProblem& p, const Plc& plc);
void raise_plc_problems(const PySurfaces& s);
std::shared_ptr<PyMesh> mesh_model(std::shared_ptr<const PyModel> model, const std::string& mesher_name,
                                   const py::kwargs& kw);

// The exception types (module.cpp).
extern py::object g_model_error, g_plc_error, g_meshing_error, g_error;
py::object make_model_error(const InvalidInput& e);

void init_model(py::module_& mod);
void init_surfaces(py::module_& mod);
void init_mesh(py::module_& mod);
void init_simulation(py::module_& mod);

}  // namespace sbrm::python
