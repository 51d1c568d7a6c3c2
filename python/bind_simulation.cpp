// sbrm.Simulation: a CVFEM/IMPES waterflood on a mesh and its time series.

#include "python/bindings.hpp"

namespace sbrm::python {

void init_simulation(py::module_& mod) {
  // ---- Simulation -----------------------------------------------------------------------------------
  py::class_<PySimulation, std::shared_ptr<PySimulation>>(
      mod, "Simulation", "A CVFEM/IMPES waterflood on a mesh and its time series.")
      .def_property_readonly(
          "times", [](const PySimulation& s) { return s.times; }, "the output times [s] (0 first)")
      .def_property_readonly(
          "sw",
          [](py::object self) {
            py::list l;
            for (const auto& v : self.cast<const PySimulation&>().sw) l.append(vec_view(v, self));
            return l;
          },
          "per output time, the water saturation per node")
      .def_property_readonly(
          "pressure",
          [](py::object self) {
            py::list l;
            for (const auto& v : self.cast<const PySimulation&>().pressure) l.append(vec_view(v, self));
            return l;
          },
          "per output time, the pressure per node [Pa]")
      .def_property_readonly(
          "final_sw",
          [](py::object self) { return vec_view(self.cast<const PySimulation&>().run.result.sw, self); })
      .def_property_readonly(
          "final_pressure",
          [](py::object self) {
            return vec_view(self.cast<const PySimulation&>().run.result.pressure, self);
          },
          "[Pa]")
      .def_property_readonly(
          "cv_volume",
          [](py::object self) { return vec_view(self.cast<const PySimulation&>().run.dual.cv_volume, self); })
      .def(
          "production",
          [](const PySimulation& s) {
            // Per report time (the times after 0): the wells' and the field's rates and volumes.
            const auto& pr = s.run.result.production;
            auto column = [&](const std::function<double(const ProductionReport&)>& f) {
              std::vector<double> v;
              for (const auto& r : pr) v.push_back(f(r));
              return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
            };
            auto series = [&](const std::function<const WellReport&(const ProductionReport&)>& x) {
              py::dict d;
              d["bhp_bar"] = column([&](const ProductionReport& r) { return x(r).bhp / 1e5; });
              d["water_rate_sm3_per_day"] =
                  column([&](const ProductionReport& r) { return x(r).water_rate * 86400; });
              d["oil_rate_sm3_per_day"] =
                  column([&](const ProductionReport& r) { return x(r).oil_rate * 86400; });
              d["water_injection_rate_sm3_per_day"] =
                  column([&](const ProductionReport& r) { return x(r).injection_rate * 86400; });
              d["water_cut"] = column([&](const ProductionReport& r) { return x(r).water_cut; });
              d["cum_water_sm3"] = column([&](const ProductionReport& r) { return x(r).cum_water; });
              d["cum_oil_sm3"] = column([&](const ProductionReport& r) { return x(r).cum_oil; });
              d["cum_water_injected_sm3"] =
                  column([&](const ProductionReport& r) { return x(r).cum_injected; });
              return d;
            };
            py::dict out, wells;
            out["time_s"] = column([](const ProductionReport& r) { return r.time; });
            for (size_t w = 0; w < s.run.result.wells.size(); ++w)
              wells[py::str(s.run.result.wells[w].name)] =
                  series([w](const ProductionReport& r) -> const WellReport& { return r.wells[w]; });
            out["wells"] = wells;
            out["field"] = series([](const ProductionReport& r) -> const WellReport& { return r.field; });
            return out;
          },
          "the production curves at the report times (as OUT/production.csv): {'time_s': array, 'wells': "
          "{name: {column: array}}, 'field': {column: array}}, rates in sm3/day, volumes in sm3, BHP in bar")
      .def(
          "report",
          [](const PySimulation& s) {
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
      "surfaces", [](std::shared_ptr<PyModel> m) { return surfaces_of(m); }, py::arg("model"),
      "Samples the curves, builds the surface mesh and the PLC and checks it exactly (problems as objects: "
      "Surfaces.problems; nothing raised).");
  mod.def(
      "mesh", &mesh_model, py::arg("model"), py::arg("mesher") = "tetgen",
      "Meshes the model with 'tetgen' (then the improvement stage, unless improve=False) or 'cgal'. Keyword "
      "arguments are mesh options: target_edge_length, tolerance, improve, well_spacing, ... go to mesh.*, "
      "any other to mesh.<mesher>.* (tetgen: min_dihedral, radius_edge, max_volume, keep_surface, ...; cgal: "
      "facet_size, cell_size, facet_distance, seed, ...). Raises PlcCheckError when the PLC fails its "
      "check.");
  mod.def(
      "simulate",
      [](std::shared_ptr<PyMesh> mesh) {
        auto s = std::make_shared<PySimulation>();
        const std::vector<std::vector<Index>>& wells = mesh->ms.run.well_nodes;
        const Model& model = mesh->model->model;
        const TetMesh& tm = mesh->ms.run.mesh;
        py::gil_scoped_release nogil;
        s->run = app::prepare_simulation(model, tm, wells, s->timings);
        app::run_simulation(s->run, model, tm, s->timings, [&](const FlowSnapshot& snap) {
          s->times.push_back(snap.time);
          s->sw.push_back(*snap.sw);
          s->pressure.push_back(*snap.pressure);
        });
        return s;
      },
      py::arg("mesh"),
      "Runs the model's waterflood (simulation.end_time must be set) on the mesh: the snapshots at the "
      "output "
      "times and the final state.");
}

}  // namespace sbrm::python
