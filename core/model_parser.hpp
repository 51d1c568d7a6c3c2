#pragma once
/// \file model_parser.hpp
/// Inside the model reader (read_model, parse_model: core/model.hpp), for its files only: one
/// member function per part of the model file, each section in its own file —
/// model_parser.cpp (the top level, the box, the boundary surfaces), model_parser_curves.cpp
/// (NURBS curves and fits), model_parser_patches.cpp, model_parser_regions_wells.cpp and
/// model_parser_options.cpp (mesh, TetGen, CGAL and simulation options).

#include <fmt/format.h>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/io/yaml_reader.hpp"
#include "core/model.hpp"
#include "core/nurbs_fit.hpp"

namespace sbrm::detail {

/// The largest ratio of a curve's weights (after its standard form, for one span) that is read.
inline constexpr double kMaxWeightRatio = 1e6;
/// Box coordinates beyond this many metres are refused (a reservoir spans kilometres).
inline constexpr double kMaxCoordinate = 1e9;

std::string fmt_point(const Vec3& p);  ///< "(x, y, z)"
std::string fmt_box(const BBox3& b);   ///< "x [a, b], y [c, d], z [e, f]"

class ModelReader : public YamlReader {
 public:
  explicit ModelReader(std::string file) : YamlReader(std::move(file)) {}

  /// The model of a loaded document; its problems are collected (diagnostics()).
  Model parse(const YAML::Node& root);

 private:
  // The top level (model_parser.cpp).
  void read_box(const YAML::Node& n, Model& m);
  bool box_ok() const { return box_axes_ok_[0] && box_axes_ok_[1] && box_axes_ok_[2]; }
  void check_boundary_surfaces(const YAML::Node& root, const Model& m);
  void warn_unused_curves(Model& m);

  // A list of named objects; calls f(node, name, obj) for each with a fresh, unique name.
  template <class F>
  void read_named_list(const YAML::Node& n, const char* section, const char* kind, F f);

  // Curves (model_parser_curves.cpp).
  void read_curves(const YAML::Node& n, Model& m);
  // The body of a NURBS curve definition (a model curve or a well trajectory).
  std::optional<NurbsCurve> read_curve_body(const YAML::Node& n, const std::string& obj, std::string& source);
  // Weights, one per control point, each positive: nullopt when they are not numbers, ok false
  // when they are numbers but wrong.
  std::optional<std::vector<double>> read_weights(const YAML::Node& wn, const std::string& obj, int np,
                                                  bool& ok);
  // Weights brought to their standard form where the curve has one span; false (reported) when
  // their ratio exceeds kMaxWeightRatio.
  bool standard_weights(const YAML::Node& wn, const std::string& obj, int p, int np, std::vector<double>& w);
  // A clamped, non-decreasing knot vector of np + p + 1 values.
  std::optional<std::vector<double>> read_knots(const YAML::Node& kn, const std::string& obj, int np, int p);
  std::optional<NurbsCurve> read_fit(const YAML::Node& n, const std::string& obj, std::string& source);
  // The curves of a fit's two methods through (near) its points.
  std::optional<NurbsCurve> interpolate(const YAML::Node& n, const std::string& obj,
                                        const std::vector<Vec3>& pts, int degree, Parametrisation kind);
  std::optional<NurbsCurve> least_squares(const YAML::Node& n, const std::string& obj,
                                          const std::vector<Vec3>& pts, int degree, Parametrisation kind);
  // Reports the first point of the curve outside the box (sampled densely).
  void check_curve_in_box(const NurbsCurve& c, const BBox3& box, double tol, const YAML::Node& n,
                          const std::string& obj, const char* what);

  // Patches (model_parser_patches.cpp).
  void read_patches(const YAML::Node& n, Model& m);
  void read_patch(const YAML::Node& e, const std::string& name, const std::string& obj, Model& m);
  bool read_patch_grid(const YAML::Node& g, const std::string& obj, PatchDef& pd);
  bool read_on_surface(const YAML::Node& n, const std::string& obj, const Model& m, PatchDef& pd);
  bool read_patch_curves(const YAML::Node& cn, const std::string& obj, PatchDef& pd,
                         std::array<std::string, 4>& names);

  // A model value outside the range a finite, bounded simulation can take: refused at its place
  // with the range and why (model_parser_options.cpp). NaN is outside every range.
  void physical_range(const YAML::Node& n, const std::string& obj, const char* key, double v, double lo,
                      double hi, const char* unit, const char* why);

  // Intersection rules (model_parser_intersections.cpp).
  void read_intersections(const YAML::Node& n, Model& m);
  std::optional<std::string> rule_patch(const YAML::Node& v, const std::string& obj, const char* what,
                                        const Model& m);
  bool rule_patches(const YAML::Node& list, const std::string& obj, const char* what, const Model& m,
                    std::vector<std::string>& names);
  bool read_cross_rule(const YAML::Node& e, const std::string& obj, const Model& m, IntersectionRule& r);
  bool read_ends_at_rule(const YAML::Node& e, const std::string& obj, const Model& m, IntersectionRule& r);
  bool read_erosion_rule(const YAML::Node& e, const std::string& obj, const Model& m,
                         std::vector<IntersectionRule>& implied);
  bool read_stratigraphic_rule(const YAML::Node& e, const std::string& obj, const Model& m,
                               std::vector<IntersectionRule>& implied);

  // Regions and wells (model_parser_regions_wells.cpp).
  void read_regions(const YAML::Node& n, Model& m);
  void read_wells(const YAML::Node& n, Model& m);
  bool read_trajectory(const YAML::Node& traj, const std::string& obj, const Model& m, WellDef& w);

  // Options (model_parser_options.cpp).
  void read_mesh(const YAML::Node& n, MeshOptions& o);
  bool read_tetgen(const YAML::Node& t, TetgenMeshOptions& o);
  void read_cgal(const YAML::Node& c, CgalMeshOptions& o);
  void read_improve(const YAML::Node& mesh, ImproveOptions& o);
  void read_simulation(const YAML::Node& n, SimulationOptions& s);
  void check_simulation_ranges(const YAML::Node& n, const std::string& obj, SimulationOptions& s);
  void read_phases(const YAML::Node& n, const std::string& obj, SimulationOptions& s);
  void read_boundaries(const YAML::Node& n, const std::string& obj, SimulationOptions& s);

  // Root causes said before their consequences (model_parser_bounds.cpp): no curves or patches,
  // a patch repeating another's curves, a tolerance as large as the curves.
  void check_root_causes(const YAML::Node& root, const Model& m);
  // The work the options imply, estimated before any (mesh.max_points, mesh.max_tets).
  void check_work_bounds(const YAML::Node& root, Model& m);

  bool box_axes_ok_[3] = {false, false, false};
  std::map<std::string, Index> curve_index_;  // kNone: defined, but broken
  std::vector<std::string> curve_names_;      // every curve defined, broken or not
};

template <class F>
void ModelReader::read_named_list(const YAML::Node& n, const char* section, const char* kind, F f) {
  if (!n.IsDefined() || n.IsNull()) return;
  if (!n.IsSequence()) {
    error(n, section,
          fmt::format("expected a list of {}s ('- name: ...' entries), found {}", kind, yaml_kind(n)));
    return;
  }
  std::map<std::string, int> seen_line;
  for (size_t i = 0; i < n.size(); ++i) {
    const YAML::Node e = n[i];
    const std::string anon = fmt::format("{} {} of '{}'", kind, i + 1, section);
    if (!e.IsMap()) {
      error(e, anon, fmt::format("expected a mapping with a 'name', found {}", yaml_kind(e)));
      continue;
    }
    const YAML::Node nn = need(e, "name", anon, fmt::format("a unique name for the {}", kind));
    if (!nn.IsDefined() || nn.IsNull()) continue;
    auto name = text(nn, anon, "name");
    if (!name) continue;
    const std::string obj = fmt::format("{} '{}'", kind, *name);
    auto [it, fresh] = seen_line.emplace(*name, loc(nn).line);
    if (!fresh) {
      error(nn, obj,
            fmt::format("duplicate name: a {} named '{}' is already defined at line {}; names must be unique",
                        kind, *name, it->second));
      continue;
    }
    f(e, *name, obj);
  }
}

}  // namespace sbrm::detail
