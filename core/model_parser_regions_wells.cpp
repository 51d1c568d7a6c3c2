// The model reader's regions (a seed point and rock properties) and wells (a type, a pressure and
// a trajectory: a polyline or a NURBS curve).

#include <fmt/format.h>

#include "core/model_parser.hpp"

namespace sbrm::detail {

void ModelReader::read_regions(const YAML::Node& n, Model& m) {
  read_named_list(
      n, "regions", "region", [&](const YAML::Node& e, const std::string& name, const std::string& obj) {
        if (!check_map(
                e, obj, "a region",
                {"name", "description", "seed", "porosity", "kh", "kv_kh", "max_volume", "initial_sw"}))
          return;
        RegionDef r;
        r.name = name;
        r.where = loc(e);
        const YAML::Node sn = need(e, "seed", obj, "a point [x, y, z] inside the region");
        if (!sn.IsDefined() || sn.IsNull()) return;
        auto s = point(sn, obj, "seed");
        if (!s) return;
        r.seed = *s;
        if (box_ok() && !m.box.contains(r.seed, 0))
          error(sn, obj,
                fmt::format("seed {} is outside the box {}; expected a point inside the region",
                            fmt_point(r.seed), fmt_box(m.box)));
        if (auto v = optional_number(e, "porosity", obj, r.porosity); v && !(*v > 0 && *v <= 1))
          error(e["porosity"], obj, fmt::format("porosity {:g} is outside (0, 1]", *v));
        if (auto v = optional_number(e, "kh", obj, r.kh_md); v && !(*v > 0))
          error(e["kh"], obj, fmt::format("kh {:g} mD must be positive", *v));
        if (auto v = optional_number(e, "kv_kh", obj, r.kv_kh); v && !(*v > 0))
          error(e["kv_kh"], obj, fmt::format("kv_kh {:g} must be positive", *v));
        r.max_volume_where = e["max_volume"].IsDefined() ? loc(e["max_volume"]) : r.where;
        if (auto v = optional_number(e, "max_volume", obj, r.max_volume); v && !(*v >= 0))
          error(e["max_volume"], obj, fmt::format("max_volume {:g} m^3 must be at least 0 (0: none)", *v));
        if (e["initial_sw"].IsDefined())
          if (auto v = number(e["initial_sw"], obj, "initial_sw")) {
            r.initial_sw = *v;
            if (!(*v >= m.simulation.swi && *v <= 1))
              error(e["initial_sw"], obj,
                    fmt::format("initial_sw {:g} must lie in [swi, 1] = [{:g}, 1]", *v, m.simulation.swi));
          }
        m.regions.push_back(r);
      });
}

void ModelReader::read_wells(const YAML::Node& n, Model& m) {
  read_named_list(
      n, "wells", "well", [&](const YAML::Node& e, const std::string& name, const std::string& obj) {
        if (!check_map(e, obj, "a well",
                       {"name", "description", "type", "trajectory", "pressure", "model", "rate",
                        "rate_basis", "radius", "skin"}))
          return;
        WellDef w;
        w.name = name;
        w.where = loc(e);
        const YAML::Node tn = need(e, "type", obj, "injector or producer");
        if (tn.IsDefined() && !tn.IsNull())
          if (auto t = choice(tn, obj, "type", {"injector", "producer"}))
            w.kind = *t == "injector" ? WellKind::Injector : WellKind::Producer;
        if (e["model"].IsDefined())
          if (auto t = choice(e["model"], obj, "model", {"peaceman", "dirichlet"}))
            w.model = *t == "dirichlet" ? WellModelKind::Dirichlet : WellModelKind::Peaceman;
        if (w.model == WellModelKind::Dirichlet) {
          const YAML::Node pn = need(e, "pressure", obj, "the pressure of the well's nodes in bar");
          if (pn.IsDefined() && !pn.IsNull())
            if (auto p = number(pn, obj, "pressure")) {
              w.pressure_bar = *p;
              physical_range(pn, obj, "pressure", *p, -kMaxPressureBar, kMaxPressureBar, "bar",
                             "beyond the stress of any rock (10 GPa)");
            }
          for (const char* key : {"rate", "rate_basis", "radius", "skin"})
            if (e[key].IsDefined())
              error(e[key], obj,
                    fmt::format(
                        "'{}' is a key of Peaceman wells; a 'model: dirichlet' well has only its pressure",
                        key));
        } else {
          if (e["pressure"].IsDefined())
            if (auto p = number(e["pressure"], obj, "pressure")) {
              w.pressure_bar = *p;
              physical_range(e["pressure"], obj, "pressure", *p, -kMaxPressureBar, kMaxPressureBar, "bar",
                             "beyond the stress of any rock (10 GPa)");
            }
          if (e["rate"].IsDefined())
            if (auto q = number(e["rate"], obj, "rate")) {
              w.rate_m3_day = *q;
              if (!(*q > 0))
                error(
                    e["rate"], obj,
                    fmt::format(
                        "rate {:g} m3/day must be positive (an injector's water, a producer's liquid)", *q));
              else
                physical_range(e["rate"], obj, "rate", *q, 0, kMaxRateM3Day, "m3/day",
                               "more than any field produces (the largest produce some 1e6 m3/day)");
            }
          if (!e["pressure"].IsDefined() && !e["rate"].IsDefined())
            error(e, obj,
                  "a Peaceman well needs a 'rate' (m3/day) or a 'pressure' (bottom-hole, bar), or both (the "
                  "pressure is then the rate's limit); or 'model: dirichlet' with its pressure");
          if (e["rate_basis"].IsDefined())
            if (auto t = choice(e["rate_basis"], obj, "rate_basis", {"surface", "reservoir"}))
              w.surface_rate = *t == "surface";
          if (auto v = optional_number(e, "radius", obj, w.radius_m); v && !(*v > 0 && *v < 100))
            error(e["radius"], obj, fmt::format("radius {:g} m must be in (0, 100)", *v));
          if (auto v = optional_number(e, "skin", obj, w.skin); v && !(*v > -10 && *v < 1000))
            error(e["skin"], obj, fmt::format("skin {:g} must be in (-10, 1000)", *v));
        }
        const YAML::Node traj =
            need(e, "trajectory", obj, "{polyline: [[x, y, z], ...]} or {nurbs: {degree, control_points}}");
        if (!traj.IsDefined() || traj.IsNull()) return;
        if (read_trajectory(traj, obj, m, w)) m.wells.push_back(std::move(w));
      });
}

bool ModelReader::read_trajectory(const YAML::Node& traj, const std::string& obj, const Model& m,
                                  WellDef& w) {
  if (!check_map(traj, obj, "a trajectory", {"polyline", "nurbs"})) return false;
  if (traj["polyline"].IsDefined() == traj["nurbs"].IsDefined()) {
    error(traj, obj, "the trajectory needs exactly one of 'polyline' or 'nurbs'");
    return false;
  }
  const double tol = m.mesh.tolerance;
  if (traj["polyline"].IsDefined()) {
    auto pts = points(traj["polyline"], obj, "trajectory points", 2);
    if (!pts) return false;
    w.polyline = *pts;
    double length = 0;
    for (size_t i = 1; i < pts->size(); ++i) length += distance((*pts)[i - 1], (*pts)[i]);
    if (!(length > tol)) {
      error(traj["polyline"], obj,
            fmt::format("the trajectory has zero length (its points coincide at {}, within the tolerance "
                        "{:g} m); expected at least two distinct points",
                        fmt_point(pts->front()), tol));
      return false;
    }
    if (box_ok())
      for (size_t i = 0; i < pts->size(); ++i)
        if (!m.box.contains((*pts)[i], tol)) {
          error(traj["polyline"][i], obj,
                fmt::format("trajectory point {} {} is outside the box {}; "
                            "expected every point inside",
                            i + 1, fmt_point((*pts)[i]), fmt_box(m.box)));
          break;
        }
    return true;
  }
  const YAML::Node cn = traj["nurbs"];
  if (!check_map(cn, obj, "a NURBS trajectory", {"degree", "control_points", "weights", "knots", "fit"}))
    return false;
  std::string source;
  auto c = read_curve_body(cn, obj, source);
  if (!c) return false;
  if (!(c->length() > tol)) {
    error(cn, obj,
          fmt::format("the trajectory has zero length (the curve stays at {}, within the tolerance {:g} m); "
                      "expected a curve between two distinct points",
                      fmt_point(c->start()), tol));
    return false;
  }
  if (box_ok()) check_curve_in_box(*c, m.box, tol, cn, obj, "the trajectory");
  w.curve = *c;
  return true;
}

}  // namespace sbrm::detail
