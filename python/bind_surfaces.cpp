// sbrm.Surfaces: curve samples, the hybrid surface mesh, the PLC, its exact check and its geometry.

#include "python/bindings.hpp"

namespace sbrm::python {

std::shared_ptr<PySurfaces> surfaces_of(std::shared_ptr<const PyModel> m) {
  auto s = std::make_shared<PySurfaces>();
  // A snapshot of the model: the stages refer to its patches, and the user may change the
  // Model object afterwards (set_option) without changing what these surfaces are of.
  s->model = std::make_shared<const PyModel>(*m);
  py::gil_scoped_release nogil;
  s->st = app::surface_stages(s->model->model, s->timings);
  return s;
}

py::dict problem_dict(const PlcProblem& p, const Plc& plc) {
  py::dict d;
  d["kind"] = to_string(p.kind);
  d["message"] = p.message;
  d["where"] = py::make_tuple(p.where.x, p.where.y, p.where.z);
  py::list names;
  for (int s : p.surfaces)
    names.append(s >= 0 && static_cast<size_t>(s) < plc.surfaces.size() ? plc.surfaces[s].name : "?");
  d["surfaces"] = names;
  if (p.gap_m >= 0) d["gap_m"] = p.gap_m;
  return d;
}

void raise_plc_problems(const PySurfaces& s) {
  py::list problems;
  for (const auto& p : s.st.check.problems) problems.append(problem_dict(p, s.st.plc));
  const std::string first = s.st.check.problems.empty() ? "" : s.st.check.problems.front().message;
  py::object exc = g_plc_error(fmt::format("{}: the PLC check found {} problem(s), first: {}", s.model->file,
                                           s.st.check.problems.size(), first));
  exc.attr("problems") = problems;
  PyErr_SetObject(g_plc_error.ptr(), exc.ptr());
  throw py::error_already_set();
}

void init_surfaces(py::module_& mod) {
  // ---- Surfaces: sampling, surface mesh, PLC, check, geometry --------------------------------------
  py::class_<PySurfaces, std::shared_ptr<PySurfaces>>(
      mod, "Surfaces",
      "The surface stages of a model: curve samples, the hybrid "
      "surface mesh, the PLC, its exact check and its geometry.")
      .def_property_readonly(
          "curve_points",
          [](py::object self) {
            const auto& s = self.cast<const PySurfaces&>();
            py::list l;
            for (const auto& c : s.st.sampling.curves) l.append(points_view(c.points, self));
            return l;
          },
          "per curve, its samples as an (n, 3) array")
      .def_property_readonly(
          "surface_points",
          [](py::object self) { return points_view(self.cast<const PySurfaces&>().st.surface.points, self); })
      .def_property_readonly(
          "surface_quads",
          [](py::object self) { return index_view(self.cast<const PySurfaces&>().st.surface.quads, self); })
      .def_property_readonly(
          "surface_triangles",
          [](py::object self) { return index_view(self.cast<const PySurfaces&>().st.surface.tris, self); })
      .def_property_readonly(
          "plc_points",
          [](py::object self) { return points_view(self.cast<const PySurfaces&>().st.plc.points, self); },
          "(n, 3) [m]")
      .def_property_readonly(
          "plc_triangles",
          [](py::object self) { return index_view(self.cast<const PySurfaces&>().st.plc.triangles, self); },
          "(t, 3) point indices")
      .def_property_readonly(
          "plc_triangle_surface",
          [](py::object self) {
            return vec_view(self.cast<const PySurfaces&>().st.plc.triangle_surface, self);
          },
          "surface id per PLC triangle")
      .def_property_readonly(
          "plc_triangle_regions",
          [](py::object self) {
            const auto& v = self.cast<const PySurfaces&>().st.plc.triangle_regions;
            return view<int>(v.data(), v.size(), 2, sizeof(std::array<int, 2>), self);
          },
          "(t, 2): the region on the side the normal points to and on the other (-1 outside)")
      .def_property_readonly("surface_names",
                             [](const PySurfaces& s) {
                               std::vector<std::string> n;
                               for (const auto& x : s.st.plc.surfaces) n.push_back(x.name);
                               return n;
                             })
      .def_property_readonly("region_names", [](const PySurfaces& s) { return s.st.plc.region_names; })
      .def_property_readonly(
          "intersections",
          [](const PySurfaces& s) { return to_python(app::intersections_json(s.model->model)); },
          "the crossings sbrm computed and resolved by the model's rules (report.json's intersections: "
          "surfaces, rule, curve, length_m, from/to with the curves they end on, exact)")
      .def_property_readonly(
          "region_volumes", [](const PySurfaces& s) { return s.st.plc.region_volume; },
          "the exact PLC region volumes [m^3] (divergence theorem)")
      .def_property_readonly("check_ok", [](const PySurfaces& s) { return s.st.check.ok(); })
      .def_property_readonly(
          "problems",
          [](const PySurfaces& s) {
            py::list l;
            for (const auto& p : s.st.check.problems) l.append(problem_dict(p, s.st.plc));
            return l;
          },
          "the PLC check's problems, dicts with kind, message, where, surfaces (and gap_m)")
      .def_property_readonly(
          "dihedral_bound_deg", [](const PySurfaces& s) { return s.st.geometry.bound_deg(); },
          "the smallest junction wedge: no conforming mesh has a larger smallest dihedral angle")
      .def(
          "report",
          [](const PySurfaces& s) {
            py::dict d;
            d["plc"] = to_python(app::plc_json(s.st));
            d["geometry"] = to_python(app::geometry_json(s.st));
            d["timings"] = to_python(s.timings);
            return d;
          },
          "report.json's plc and geometry sections");
}

}  // namespace sbrm::python
