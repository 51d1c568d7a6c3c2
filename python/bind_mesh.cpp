// sbrm.Mesh and sbrm.DualMesh: a tet mesh of a model and its median-dual control volumes.

#include <mutex>

#include "python/bindings.hpp"

namespace sbrm::python {

std::shared_ptr<PyMesh> mesh_model(std::shared_ptr<const PyModel> model, const std::string& mesher_name,
                                   const py::kwargs& kw) {
  const app::Mesher mesher = app::parse_mesher(mesher_name);
  if (mesher == app::Mesher::Cgal && !app::cgal_mesh3_built())
    throw InvalidInput("mesher 'cgal': this sbrm was built without CGAL Mesh_3 (-DSBRM_WITH_CGAL_MESH3=ON)");
  if (!kw.empty()) {
    auto changed = std::make_shared<PyModel>(*model);
    apply_mesh_kwargs(*changed, app::to_string(mesher), kw);
    model = changed;
  }
  auto s = surfaces_of(model);
  if (!s->st.check.ok()) raise_plc_problems(*s);
  auto m = std::make_shared<PyMesh>();
  m->model = s->model;  // the surfaces' snapshot: later changes of the Model object leave the mesh as it is
  m->surfaces = s;
  {
    py::gil_scoped_release nogil;
    // One mesher run at a time in a process (the forked mesher child and the mesher libraries'
    // global state are not made for concurrent calls); other Python threads wait here without
    // the GIL. For meshes in parallel, use processes (sbrm batch, multiprocessing).
    static std::mutex meshing;
    std::lock_guard<std::mutex> lock(meshing);
    m->ms = app::mesh_stage(m->model->model, s->st, mesher, m->timings);
  }
  return m;
}

void init_mesh(py::module_& mod) {
  // ---- Mesh -------------------------------------------------------------------------------------
  py::class_<PyMesh, std::shared_ptr<PyMesh>>(
      mod, "Mesh",
      "A tet mesh of a model (TetGen, improved, or CGAL Mesh_3) with its "
      "quality. Arrays are read-only views of the C++ mesh.")
      .def_property_readonly("mesher", [](const PyMesh& m) { return app::to_string(m.ms.run.mesher); })
      .def_property_readonly(
          "options", [](const PyMesh& m) { return m.ms.run.options; }, "the mesher's switches or criteria")
      .def_property_readonly(
          "model", [](const PyMesh& m) { return std::const_pointer_cast<PyModel>(m.model); },
          "the model meshed (with the keyword options applied)")
      .def_property_readonly("surfaces",
                             [](const PyMesh& m) { return std::const_pointer_cast<PySurfaces>(m.surfaces); })
      .def_property_readonly(
          "points",
          [](py::object self) { return points_view(self.cast<const PyMesh&>().ms.run.mesh.points, self); },
          "(n, 3) float64 [m]")
      .def_property_readonly(
          "tets",
          [](py::object self) { return index_view(self.cast<const PyMesh&>().ms.run.mesh.tets, self); },
          "(m, 4) int32, positive orientation")
      .def_property_readonly(
          "tet_region",
          [](py::object self) { return vec_view(self.cast<const PyMesh&>().ms.run.mesh.tet_region, self); },
          "(m,) int32 region index")
      .def_property_readonly(
          "faces",
          [](py::object self) { return index_view(self.cast<const PyMesh&>().ms.run.mesh.faces, self); },
          "(f, 3) int32: faces on model surfaces")
      .def_property_readonly(
          "face_surface",
          [](py::object self) { return vec_view(self.cast<const PyMesh&>().ms.run.mesh.face_surface, self); })
      .def_property_readonly(
          "point_well",
          [](py::object self) { return vec_view(self.cast<const PyMesh&>().ms.run.mesh.point_well, self); },
          "(n,) int32 well index, -1 where none")
      .def_property_readonly("region_names", [](const PyMesh& m) { return m.ms.run.mesh.region_names; })
      .def_property_readonly("surface_names", [](const PyMesh& m) { return m.ms.run.mesh.surface_names; })
      .def_property_readonly("well_names", [](const PyMesh& m) { return m.ms.run.mesh.well_names; })
      .def_property_readonly(
          "seconds", [](const PyMesh& m) { return m.ms.run.seconds; }, "the mesher's wall time [s]")
      .def_property_readonly(
          "aspect_ratio",
          [](py::object self) {
            auto& m = self.cast<PyMesh&>();
            const auto& t = m.assess().quality.tets;
            return view<double>(reinterpret_cast<const char*>(t.data()) + offsetof(TetQuality, aspect_ratio),
                                t.size(), 0, sizeof(TetQuality), self);
          },
          "(m,) TetGen's aspect ratio per tet (longest edge / smallest height)")
      .def_property_readonly(
          "radius_edge",
          [](py::object self) {
            auto& m = self.cast<PyMesh&>();
            const auto& t = m.assess().quality.tets;
            return view<double>(reinterpret_cast<const char*>(t.data()) + offsetof(TetQuality, radius_edge),
                                t.size(), 0, sizeof(TetQuality), self);
          },
          "(m,) circumradius / shortest edge per tet")
      .def_property_readonly(
          "volume",
          [](py::object self) {
            auto& m = self.cast<PyMesh&>();
            const auto& t = m.assess().quality.tets;
            return view<double>(reinterpret_cast<const char*>(t.data()) + offsetof(TetQuality, volume),
                                t.size(), 0, sizeof(TetQuality), self);
          },
          "(m,) tet volumes [m^3]")
      .def_property_readonly(
          "dihedral_deg",
          [](py::object self) {
            auto& m = self.cast<PyMesh&>();
            const auto& t = m.assess().quality.tets;
            return view<double>(reinterpret_cast<const char*>(t.data()) + offsetof(TetQuality, dihedral_deg),
                                t.size(), 6, sizeof(TetQuality), self);
          },
          "(m, 6) dihedral angles at the edges 01, 02, 03, 12, 13, 23 [degrees]")
      .def(
          "region_volumes",
          [](PyMesh& m) {
            const app::Assessment& a = m.assess();
            py::list l;
            for (size_t r = 0; r < a.quality.regions.size(); ++r) {
              py::dict d;
              d["name"] = a.quality.regions[r].name;
              d["tets"] = a.quality.regions[r].tets;
              d["volume"] = a.quality.regions[r].volume;
              d["exact_volume"] = a.exact_volume[r];
              d["volume_rel_error"] =
                  std::abs(a.quality.regions[r].volume - a.exact_volume[r]) / a.exact_volume[r];
              l.append(d);
            }
            return l;
          },
          "per region: tets, mesh volume, the exact PLC volume and their relative difference")
      .def(
          "report",
          [](PyMesh& m) {
            const app::Assessment& a = m.assess();
            py::dict d;
            d["mesh"] = to_python(app::mesh_json(m.ms.run, a, m.model->model, m.ms.wells));
            d["quality"] = to_python(app::quality_json(a.quality));
            d["mesh_dual"] = to_python(app::dual_json(*a.dual));
            d["conformity"] = to_python(app::conformity_json(a, true));
            d["exactness"] = to_python(app::exactness_json(a));
            if (!a.fidelity.empty())
              d["surface_fidelity"] = to_python(app::fidelity_json(a.fidelity, m.ms.run.facet_distance));
            d["timings"] = to_python(m.timings);
            return d;
          },
          "report.json's mesh, quality, mesh_dual, conformity and exactness sections (as sbrm mesh writes "
          "them)")
      .def(
          "dual",
          [](const PyMesh& m) {
            auto d = std::make_shared<PyDual>();
            const TetMesh& tm = m.ms.run.mesh;
            {
              py::gil_scoped_release nogil;
              d->dual = build_dual_mesh(tm);
              Permeability unit;
              unit.kh.assign(tm.tets.size(), 1.0);
              unit.kv.assign(tm.tets.size(), 1.0);
              d->trans = edge_transmissibility(tm, d->dual, unit);
              d->counts = count_wrong_sign_edges(tm, d->dual, d->trans);
              d->wrong.resize(d->trans.size());
              for (size_t e = 0; e < d->trans.size(); ++e) d->wrong[e] = d->trans[e] < 0;
              d->tet_wrong.assign(tm.tets.size(), 0);
              for (size_t t = 0; t < tm.tets.size(); ++t)
                for (Index e : d->dual.tet_edges[t])
                  d->tet_wrong[t] = static_cast<std::int8_t>(d->tet_wrong[t] + d->wrong[e]);
            }
            return d;
          },
          "The median-dual mesh and the CVFEM coefficients for an isotropic unit permeability.")
      .def(
          "to_meshio",
          [](py::object self) {
            const auto& m = self.cast<const PyMesh&>();
            py::module_ meshio = py::module_::import("meshio");
            py::list cells;
            cells.append(py::make_tuple("tetra", index_view(m.ms.run.mesh.tets, self)));
            py::dict cell_data;
            py::list region;
            region.append(vec_view(m.ms.run.mesh.tet_region, self));
            cell_data["region"] = region;
            py::dict point_data;
            point_data["well_id"] = vec_view(m.ms.run.mesh.point_well, self);
            return meshio.attr("Mesh")(points_view(m.ms.run.mesh.points, self), cells,
                                       py::arg("point_data") = point_data, py::arg("cell_data") = cell_data);
          },
          "A meshio.Mesh of the tets (cell data 'region', point data 'well_id'); its arrays view this mesh.")
      .def("__repr__", [](const PyMesh& m) {
        return fmt::format("<sbrm.Mesh {} of '{}': {} nodes, {} tets>", app::label(m.ms.run.mesher),
                           m.model->model.name, m.ms.run.mesh.points.size(), m.ms.run.mesh.tets.size());
      });

  py::class_<PyDual, std::shared_ptr<PyDual>>(
      mod, "DualMesh",
      "The median-dual control volumes of a mesh and its CVFEM coefficients (isotropic unit K).")
      .def_property_readonly(
          "edges", [](py::object self) { return index_view(self.cast<const PyDual&>().dual.edges, self); },
          "(e, 2) node pairs, first < second")
      .def_property_readonly(
          "edge_area",
          [](py::object self) { return points_view(self.cast<const PyDual&>().dual.edge_area, self); },
          "(e, 3) dual-face vector areas [m^2]")
      .def_property_readonly(
          "cv_volume",
          [](py::object self) { return vec_view(self.cast<const PyDual&>().dual.cv_volume, self); },
          "(n,) control volumes [m^3]")
      .def_property_readonly(
          "transmissibility",
          [](py::object self) { return vec_view(self.cast<const PyDual&>().trans, self); },
          "(e,) T_ij; negative on a wrong-sign edge")
      .def_property_readonly(
          "wrong_sign", [](py::object self) { return vec_view(self.cast<const PyDual&>().wrong, self); },
          "(e,) int8, 1 on a wrong-sign edge")
      .def_property_readonly(
          "tet_wrong_sign_edges",
          [](py::object self) { return vec_view(self.cast<const PyDual&>().tet_wrong, self); },
          "(m,) int8: wrong-sign edges of each tet (0..6)")
      .def_property_readonly(
          "wrong_sign_edges", [](const PyDual& d) { return d.counts.total; },
          "the count report.json gives (mesh_dual.wrong_sign_edges)");
}

}  // namespace sbrm::python
