// The Python module `sbrm` (pybind11): the library's stages as Python objects, not the command line.
// Mesh data come back as numpy arrays over the C++ vectors (no copy; read-only, each array keeping its
// owner alive); model errors become sbrm.ModelError with the file, line, column and object.

#include "python/bindings.hpp"

namespace sbrm::python {

py::object g_model_error, g_plc_error, g_meshing_error, g_error;

py::object make_model_error(const InvalidInput& e) {
  py::object exc = g_model_error(e.what());
  py::list problems;
  for (const Diagnostic& d : e.diagnostics()) {
    py::dict p;
    p["file"] = d.where.file;
    p["line"] = d.where.line;
    p["column"] = d.where.column;
    p["object"] = d.object;
    p["message"] = d.message;
    problems.append(p);
  }
  exc.attr("problems") = problems;
  const Diagnostic first = e.diagnostics().empty() ? Diagnostic{} : e.diagnostics().front();
  exc.attr("file") = first.where.file;
  exc.attr("line") = first.where.line;
  exc.attr("column") = first.where.column;
  exc.attr("object") = first.object;
  return exc;
}

}  // namespace sbrm::python

using namespace sbrm;
using namespace sbrm::python;

PYBIND11_MODULE(_sbrm, mod) {
  mod.doc() =
      "sbrm: surface-based reservoir models (NURBS curves -> Coons patches -> PLC -> TetGen/CGAL tets -> "
      "CVFEM waterflood), the library's stages from Python. Arrays are read-only numpy views of the C++ "
      "data (no copy); each keeps its owner alive.";
  g_error = py::reinterpret_borrow<py::object>(
      py::exception<sbrm::Error>(mod, "SbrmError", PyExc_RuntimeError).ptr());
  g_model_error = py::reinterpret_borrow<py::object>(
      py::exception<InvalidInput>(mod, "ModelError", PyExc_ValueError).ptr());
  g_plc_error = py::reinterpret_borrow<py::object>(
      py::exception<PlcProblem>(mod, "PlcCheckError", g_model_error.ptr()).ptr());
  g_meshing_error = py::reinterpret_borrow<py::object>(
      py::exception<MeshingFailed>(mod, "MeshingError", g_error.ptr()).ptr());
  mod.attr("ModelError").attr("__doc__") =
      "An invalid model: .problems is a list of dicts (file, line, column, object, message); .file, .line, "
      ".column and .object are the first problem's.";
  mod.attr("PlcCheckError").attr("__doc__") =
      "The model's PLC failed its exact check: .problems is a list of dicts (kind, message, where, "
      "surfaces).";
  mod.attr("MeshingError").attr("__doc__") =
      "The mesher failed: .kind, .code, .signal as in report.json's error.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidInput& e) {
      py::object exc = make_model_error(e);
      PyErr_SetObject(g_model_error.ptr(), exc.ptr());
    } catch (const MeshingFailed& e) {
      py::object exc = g_meshing_error(e.what());
      exc.attr("kind") = to_string(e.kind());
      exc.attr("code") = e.code();
      exc.attr("signal") = e.signal();
      PyErr_SetObject(g_meshing_error.ptr(), exc.ptr());
    } catch (const sbrm::Error& e) {
      PyErr_SetString(g_error.ptr(), e.what());
    }
  });

  init_model(mod);
  init_surfaces(mod);
  init_mesh(mod);
  init_simulation(mod);
  mod.attr("__version__") = SBRM_VERSION;
  mod.attr("cgal_mesh3") = app::cgal_mesh3_built();
}
