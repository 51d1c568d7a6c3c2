// The model reader's option blocks: mesh (with its tetgen and cgal blocks) and simulation.

#include <fmt/format.h>

#include <cmath>
#include <tuple>

#include "core/model_parser.hpp"

namespace sbrm::detail {

void ModelReader::read_mesh(const YAML::Node& n, MeshOptions& o) {
  const std::string obj = "mesh options";
  if (!check_map(n, obj, "mesh options",
                 {"target_edge_length", "tolerance", "curve_sampling", "tetgen", "cgal", "well_spacing",
                  "well_size", "well_growth", "improve", "max_points", "max_tets", "min_wedge_angle"}))
    return;
  positive_number(n, "target_edge_length", obj, o.target_edge_length, "m");
  positive_number(n, "tolerance", obj, o.tolerance, "m");
  if (auto v = optional_number(n, "min_wedge_angle", obj, o.min_wedge_angle); v && !(*v >= 0 && *v < 90))
    error(n["min_wedge_angle"], obj,
          fmt::format("min_wedge_angle {:g} degrees must be in [0, 90) (0: any)", *v));
  positive_number(n, "well_spacing", obj, o.well_spacing, "m");
  positive_number(n, "well_size", obj, o.well_size, "m");
  if (auto v = optional_number(n, "well_growth", obj, o.well_growth); v && !(*v >= 0))
    error(n["well_growth"], obj, fmt::format("well_growth {:g} must be at least 0", *v));
  if (n["curve_sampling"].IsDefined())
    if (auto s = choice(n["curve_sampling"], obj, "curve_sampling", {"arc_length", "parameter"}))
      o.sampling = *s == "arc_length" ? CurveSamplingRule::ArcLength : CurveSamplingRule::Parameter;
  if (const YAML::Node i = n["improve"]; i.IsDefined()) read_improve(n, o.improve);
  if (const YAML::Node t = n["tetgen"]; t.IsDefined() && !read_tetgen(t, o.tetgen)) return;
  if (const YAML::Node c = n["cgal"]; c.IsDefined()) read_cgal(c, o.cgal);
}

// False when the block is not a mapping (then the cgal block is not read either).
bool ModelReader::read_tetgen(const YAML::Node& t, TetgenMeshOptions& o) {
  const std::string obj = "mesh.tetgen options";
  if (!check_map(t, obj, "TetGen options",
                 {"quality", "radius_edge", "min_dihedral", "max_volume", "keep_surface", "time_limit",
                  "optimize_level", "optimize_scheme", "max_dihedral"}))
    return false;
  flag(t, "quality", obj, o.quality);
  flag(t, "keep_surface", obj, o.keep_surface);
  if (auto v = optional_number(t, "radius_edge", obj, o.radius_edge); v && !(*v > 1.0))
    error(t["radius_edge"], obj, fmt::format("radius_edge {:g} must exceed 1.0 (TetGen's -q bound)", *v));
  if (auto v = optional_number(t, "min_dihedral", obj, o.min_dihedral); v && !(*v >= 0 && *v < 70))
    error(t["min_dihedral"], obj, fmt::format("min_dihedral {:g} degrees must be in [0, 70)", *v));
  if (auto v = optional_number(t, "max_volume", obj, o.max_volume); v && !(*v >= 0))
    error(t["max_volume"], obj, fmt::format("max_volume {:g} m^3 must be at least 0 (0: none)", *v));
  for (auto [key, target, hi] :
       {std::tuple{"optimize_level", &o.optimize_level, 10}, {"optimize_scheme", &o.optimize_scheme, 7}}) {
    double x = *target;
    if (auto v = optional_number(t, key, obj, x); v) {
      if (!(*v >= 0 && *v <= hi && *v == std::floor(*v)))
        error(t[key], obj, fmt::format("{} {:g} must be a whole number in [0, {}]", key, *v, hi));
      else
        *target = static_cast<int>(*v);
    }
  }
  if (auto v = optional_number(t, "max_dihedral", obj, o.max_dihedral); v && !(*v > 90 && *v < 180))
    error(t["max_dihedral"], obj, fmt::format("max_dihedral {:g} degrees must be in (90, 180)", *v));
  if (auto v = optional_number(t, "time_limit", obj, o.time_limit_s); v && !(*v > 0))
    error(t["time_limit"], obj, fmt::format("time_limit {:g} s must be positive", *v));
  return true;
}

// mesh.improve: true, false, or a mapping of the stage's options.
void ModelReader::read_improve(const YAML::Node& mesh, ImproveOptions& o) {
  const YAML::Node n = mesh["improve"];
  if (n.IsScalar()) {
    flag(mesh, "improve", "mesh options", o.enabled);
    return;
  }
  const std::string obj = "mesh.improve options";
  if (!check_map(n, obj, "improvement stage options",
                 {"enabled", "max_passes", "aspect_work", "flips", "smoothing", "facet_smoothing"}))
    return;
  for (auto [key, target] : {std::pair{"enabled", &o.enabled},
                             {"flips", &o.flips},
                             {"smoothing", &o.smoothing},
                             {"facet_smoothing", &o.facet_smoothing}})
    flag(n, key, obj, *target);
  double passes = o.max_passes;
  if (auto v = optional_number(n, "max_passes", obj, passes); v) {
    if (!(*v >= 0 && *v <= 100 && *v == std::floor(*v)))
      error(n["max_passes"], obj, fmt::format("max_passes {:g} must be a whole number in [0, 100]", *v));
    else
      o.max_passes = static_cast<int>(*v);
  }
  if (auto v = optional_number(n, "aspect_work", obj, o.aspect_work); v && !(*v > 1.2248))
    error(n["aspect_work"], obj,
          fmt::format("aspect_work {:g} must exceed 1.2248 (the regular tet's aspect ratio is 1.2247)", *v));
}

void ModelReader::read_cgal(const YAML::Node& c, CgalMeshOptions& o) {
  const std::string obj = "mesh.cgal options";
  if (!check_map(c, obj, "CGAL Mesh_3 options",
                 {"facet_size", "facet_distance", "facet_angle", "cell_size", "cell_radius_edge", "edge_size",
                  "odt", "lloyd", "perturb", "exude", "time_limit", "seed", "parallel"}))
    return;
  for (auto [key, target] : {std::pair{"odt", &o.odt},
                             {"lloyd", &o.lloyd},
                             {"perturb", &o.perturb},
                             {"exude", &o.exude},
                             {"parallel", &o.parallel}})
    flag(c, key, obj, *target);
  positive_number(c, "facet_size", obj, o.facet_size, "m");
  positive_number(c, "facet_distance", obj, o.facet_distance, "m");
  positive_number(c, "cell_size", obj, o.cell_size, "m");
  positive_number(c, "edge_size", obj, o.edge_size, "m");
  positive_number(c, "time_limit", obj, o.time_limit_s, "s");
  if (auto v = optional_number(c, "facet_angle", obj, o.facet_angle); v && !(*v > 0 && *v <= 30))
    error(c["facet_angle"], obj,
          fmt::format("facet_angle {:g} degrees must be in (0, 30] (Mesh_3 terminates only "
                      "up to 30 degrees)",
                      *v));
  if (auto v = optional_number(c, "cell_radius_edge", obj, o.cell_radius_edge); v && !(*v >= 2))
    error(c["cell_radius_edge"], obj,
          fmt::format("cell_radius_edge {:g} must be at least 2 (Mesh_3 terminates only "
                      "for bounds of 2 and more)",
                      *v));
  if (c["seed"].IsDefined())
    if (auto v = integer(c["seed"], obj, "seed")) {
      if (*v < 0)
        error(c["seed"], obj, fmt::format("seed {} must be at least 0", *v));
      else
        o.seed = static_cast<unsigned>(*v);
    }
}

void ModelReader::physical_range(const YAML::Node& n, const std::string& obj, const char* key, double v,
                                 double lo, double hi, const char* unit, const char* why) {
  if (v >= lo && v <= hi) return;
  error(n, obj,
        fmt::format("{} {:g}{}{} is outside [{:g}, {:g}]{}{}: {}", key, v, *unit ? " " : "", unit, lo, hi,
                    *unit ? " " : "", unit, why));
}

// Values no bounded run can follow (issue 23: 1e30 s, a CFL of 1e-12, a viscosity near 0 ran
// until killed), each refused at its key with the range; and simulation.max_steps.
void ModelReader::check_simulation_ranges(const YAML::Node& n, const std::string& obj, SimulationOptions& s) {
  if (n["end_time"].IsDefined() && s.end_time_s > 0)
    physical_range(n["end_time"], obj, "end_time", s.end_time_s, 0, kMaxEndTime, "s",
                   "more than 100,000 years of flow; expected a production time in seconds");
  if (n["cfl"].IsDefined() && s.cfl > 0)
    physical_range(n["cfl"], obj, "cfl", s.cfl, 1e-4, 1, "",
                   "below 1e-4 every step is 10,000 times smaller than a stable one; expected 0.1 to 1");
  for (const char* key : {"viscosity_water", "viscosity_oil"})
    if (n[key].IsDefined()) {
      const double v = std::string(key) == "viscosity_water" ? s.viscosity_water_cp : s.viscosity_oil_cp;
      if (v > 0)
        physical_range(n[key], obj, key, v, 1e-3, 1e7, "cP",
                       "fluids lie between a gas's 0.01 cP and a bitumen's 1e6 cP; a value near 0 makes the "
                       "mobility, and the stable step, unbounded");
    }
  if (n["max_steps"].IsDefined())
    if (auto v = integer(n["max_steps"], obj, "max_steps")) {
      s.max_steps = *v;
      s.max_steps_where = loc(n["max_steps"]);
      physical_range(n["max_steps"], obj, "max_steps", *v, 1, 1e9, "",
                     "the bound on the time steps of the run (default 1,000,000)");
    }
}

void ModelReader::read_simulation(const YAML::Node& n, SimulationOptions& s) {
  const std::string obj = "simulation options";
  if (!check_map(n, obj, "simulation options",
                 {"end_time",
                  "viscosity_water",
                  "viscosity_oil",
                  "swi",
                  "brooks_corey_lambda",
                  "initial_sw",
                  "pressure",
                  "inflow",
                  "outlet",
                  "cfl",
                  "outputs",
                  "linear_solver",
                  "transport",
                  "time_stepping",
                  "implicit_below",
                  "max_saturation_change",
                  "gravity",
                  "density_water",
                  "density_oil",
                  "capillary",
                  "fvf_water",
                  "fvf_oil",
                  "breakthrough_water_cut",
                  "max_steps"}))
    return;
  s.where = loc(n);
  read_boundaries(n, obj, s);
  if (auto v = optional_number(n, "cfl", obj, s.cfl); v && !(*v > 0 && *v <= 1))
    error(n["cfl"], obj, fmt::format("cfl {:g} must be in (0, 1]", *v));
  if (n["outputs"].IsDefined())
    if (auto v = integer(n["outputs"], obj, "outputs")) {
      s.outputs = *v;
      if (*v < 1 || *v > 10000)
        error(n["outputs"], obj,
              fmt::format("outputs {} must be from 1 to 10000 (each is a VTU file of the whole mesh)", *v));
    }
  positive_number(n, "end_time", obj, s.end_time_s, "s");
  positive_number(n, "viscosity_water", obj, s.viscosity_water_cp, "cP");
  positive_number(n, "viscosity_oil", obj, s.viscosity_oil_cp, "cP");
  check_simulation_ranges(n, obj, s);
  positive_number(n, "brooks_corey_lambda", obj, s.brooks_corey_lambda, "");
  if (auto v = optional_number(n, "swi", obj, s.swi); v && !(*v >= 0 && *v < 1))
    error(n["swi"], obj, fmt::format("swi {:g} must be in [0, 1)", *v));
  s.initial_sw = s.swi;
  if (auto v = optional_number(n, "initial_sw", obj, s.initial_sw); v && !(*v >= s.swi && *v <= 1))
    error(n["initial_sw"], obj, fmt::format("initial_sw {:g} must lie in [swi, 1] = [{:g}, 1]", *v, s.swi));
  if (n["pressure"].IsDefined())
    if (auto p = choice(n["pressure"], obj, "pressure", {"every_step", "fixed"}))
      s.fixed_pressure = *p == "fixed";
  if (n["linear_solver"].IsDefined())
    if (auto p = choice(n["linear_solver"], obj, "linear_solver", {"auto", "amg", "cg", "ldlt"}))
      s.linear_solver = *p;
  if (n["transport"].IsDefined())
    if (auto p = choice(n["transport"], obj, "transport", {"first_order", "second_order"})) {
      s.transport = *p;
      s.transport_given = true;
    }
  if (n["time_stepping"].IsDefined())
    if (auto p = choice(n["time_stepping"], obj, "time_stepping", {"explicit", "adaptive", "implicit"})) {
      s.time_stepping = *p;
      s.time_stepping_given = true;
    }
  if (auto v = optional_number(n, "implicit_below", obj, s.implicit_below); v && !(*v >= 0 && *v <= 1))
    error(n["implicit_below"], obj, fmt::format("implicit_below {:g} must be in [0, 1]", *v));
  if (auto v = optional_number(n, "max_saturation_change", obj, s.max_saturation_change);
      v && !(*v > 0 && *v <= 1))
    error(n["max_saturation_change"], obj, fmt::format("max_saturation_change {:g} must be in (0, 1]", *v));
  else if (v)
    physical_range(
        n["max_saturation_change"], obj, "max_saturation_change", *v, 1e-4, 1, "",
        "below 1e-4 an implicit step moves the saturation by less than rounding; expected 0.05 to 0.5");
  read_phases(n, obj, s);
}

// Gravity, densities, capillary pressure, formation volume factors.
void ModelReader::read_phases(const YAML::Node& n, const std::string& obj, SimulationOptions& s) {
  if (n["gravity"].IsDefined()) {
    if (n["gravity"].IsScalar() && (n["gravity"].Scalar() == "true" || n["gravity"].Scalar() == "false"))
      s.gravity = n["gravity"].Scalar() == "true";
    else
      error(n["gravity"], obj, "gravity must be true or false");
  }
  positive_number(n, "density_water", obj, s.density_water, "kg/m3");
  positive_number(n, "density_oil", obj, s.density_oil, "kg/m3");
  for (const char* key : {"density_water", "density_oil"})
    if (n[key].IsDefined()) {
      const double v = std::string(key) == "density_water" ? s.density_water : s.density_oil;
      if (v > 0)
        physical_range(n[key], obj, key, v, 1, 2e4, "kg/m3", "liquids lie between 500 and 1,500 kg/m3");
    }
  positive_number(n, "fvf_water", obj, s.fvf_water, "rm3/sm3");
  positive_number(n, "fvf_oil", obj, s.fvf_oil, "rm3/sm3");
  if (auto v = optional_number(n, "breakthrough_water_cut", obj, s.breakthrough_water_cut);
      v && !(*v > 0 && *v < 1))
    error(n["breakthrough_water_cut"], obj, fmt::format("breakthrough_water_cut {:g} must be in (0, 1)", *v));
  if (const YAML::Node c = n["capillary"]; c.IsDefined()) {
    if (check_map(c, obj, "the capillary pressure {entry_pressure, max_pressure}",
                  {"entry_pressure", "max_pressure"})) {
      if (auto v = number(need(c, "entry_pressure", obj, "the Brooks-Corey entry pressure in bar"), obj,
                          "capillary entry_pressure")) {
        s.capillary_entry_bar = *v;
        if (!(*v > 0))
          error(c["entry_pressure"], obj, fmt::format("entry_pressure {:g} bar must be positive", *v));
        else
          physical_range(
              c["entry_pressure"], obj, "entry_pressure", *v, 0, kMaxPressureBar, "bar",
              "beyond the stress of any rock; the explicit capillary step falls as 1/entry_pressure");
      }
      s.capillary_max_bar = s.capillary_entry_bar * std::pow(0.01, -1.0 / s.brooks_corey_lambda);
      if (auto v = optional_number(c, "max_pressure", obj, s.capillary_max_bar);
          v && !(*v >= s.capillary_entry_bar))
        error(c["max_pressure"], obj,
              fmt::format("max_pressure {:g} bar must be at least the entry pressure {:g} bar", *v,
                          s.capillary_entry_bar));
    }
  }
  const bool phases = s.gravity || s.capillary_entry_bar > 0;
  if (phases && s.transport_given && s.transport != "first_order")
    error(n["transport"], obj,
          "with gravity or capillary pressure the transport is first order (each phase upwinded by its own "
          "potential, explicit); expected transport: first_order or no transport key");
  if (phases && s.time_stepping_given && s.time_stepping != "explicit")
    error(
        n["time_stepping"], obj,
        "with gravity or capillary pressure the time stepping is explicit; expected time_stepping: explicit "
        "or no time_stepping key");
}

// The inflow {surface, velocity} and outlet {surface, pressure} boundaries.
void ModelReader::read_boundaries(const YAML::Node& n, const std::string& obj, SimulationOptions& s) {
  if (const YAML::Node in = n["inflow"]; in.IsDefined()) {
    if (check_map(in, obj, "the inflow boundary {surface, velocity}", {"surface", "velocity"})) {
      if (auto t = text(need(in, "surface", obj, "the name of the surface water enters through"), obj,
                        "inflow surface"))
        s.inflow_surface = *t;
      if (auto v =
              number(need(in, "velocity", obj, "the inflow Darcy velocity in m/s"), obj, "inflow velocity")) {
        s.inflow_velocity = *v;
        if (!(*v > 0))
          error(in["velocity"], obj, fmt::format("inflow velocity {:g} m/s must be positive", *v));
        else
          physical_range(in["velocity"], obj, "inflow velocity", *v, 0, 1e-1, "m/s",
                         "Darcy velocities in a reservoir are below 1e-4 m/s (9 m/day)");
      }
    }
  }
  if (const YAML::Node out = n["outlet"]; out.IsDefined()) {
    if (check_map(out, obj, "the outlet boundary {surface, pressure}", {"surface", "pressure"})) {
      if (auto t = text(need(out, "surface", obj, "the name of the surface held at the outlet pressure"), obj,
                        "outlet surface"))
        s.outlet_surface = *t;
      if (auto v = number(need(out, "pressure", obj, "the outlet pressure in bar"), obj, "outlet pressure")) {
        s.outlet_pressure_bar = *v;
        physical_range(out["pressure"], obj, "outlet pressure", *v, -kMaxPressureBar, kMaxPressureBar, "bar",
                       "beyond the stress of any rock (10 GPa)");
      }
    }
  }
}

}  // namespace sbrm::detail
