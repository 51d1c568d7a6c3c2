#pragma once
/// \file model.hpp
/// The reservoir model as read from a model file (schema: data/README.md): the box, named NURBS
/// curves, Coons patches on them, regions, wells, mesh options and simulation options.

#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/coons_patch.hpp"
#include "core/error.hpp"
#include "core/mesh_options.hpp"
#include "core/nurbs_curve.hpp"

namespace sbrm {

struct CurveDef {
  std::string name;
  NurbsCurve curve;
  /// "control_points", "fit:interpolate", "fit:least_squares"; for curves sbrm derived itself
  /// (meshing/intersections.hpp): "derived:intersection" (where two patches cross) or
  /// "derived:split" (a part of a model curve cut where an intersection curve ends on it)
  std::string source;
  SourceLocation where;
};

/// What a patch is in the model (documentation for the user; the geometry does not depend on it).
enum class PatchRole { Unspecified, Top, Bottom, Horizon, Fault, Other };
/// "" (unspecified), "top", "bottom", "horizon", "fault", "other": the model file's spelling.
const char* to_string(PatchRole r);
/// The inverse of to_string for the five named roles; std::nullopt for any other text.
std::optional<PatchRole> parse_patch_role(std::string_view s);

/// Where a patch cut from a curved model patch by an intersection (meshing/intersections.hpp) lies
/// on that patch's surface. Its grid is the model patch's surface at the (u, v) that the discrete
/// Coons patch of its edges' (u, v) gives, so the cut follows the surface it was cut from, not a
/// new Coons patch of its own four curves.
struct PatchWithin {
  CoonsPatch surface;  ///< the surface of the model patch it was cut from
  /// Per edge of this patch (PatchEdge order), along the edge's curve: curve parameters
  /// (increasing) and the model patch's (u, v) there, linear in between; on a derived curve
  /// (`project`) each sample is then projected onto the surface from that start.
  std::array<std::vector<double>, 4> curve_u;
  std::array<std::vector<std::array<double, 2>>, 4> uv;
  std::array<bool, 4> project{};
  /// The model patch's (u, v) at curve parameter cu of edge e.
  std::array<double, 2> uv_at(int e, double cu) const;

  /// The map of a patch whose four edge curves lie on `surface` (a model file's `on_surface`,
  /// as sbrm build --write-model writes it), found by projection: an edge on one of the surface's
  /// edges is located there, any other edge is sampled and projected onto the surface. Throws
  /// InvalidInput (unlocated: the reader adds where) when an edge lies further than `tolerance`
  /// from the surface.
  static std::shared_ptr<const PatchWithin> by_projection(const CoonsPatch& surface,
                                                          const std::array<const NurbsCurve*, 4>& edges,
                                                          double tolerance);
};

struct PatchDef {
  std::string name;
  std::array<Index, 4> curves{};  ///< curve indices in the order (v=0, v=1, u=0, u=1)
  PatchRole role = PatchRole::Unspecified;
  std::optional<std::array<int, 2>> grid;  ///< points along u and v, if the file fixes them
  CoonsPatch patch;                        ///< built and corner-checked by the parser
  SourceLocation where;
  std::string origin;  ///< the model patch this one was cut from by an intersection ("" = itself)
  std::shared_ptr<const PatchWithin> within;  ///< set for a part of a curved patch (see above)
};

/// What happens where two patches cross with no curve drawn where they meet (the model's
/// `intersections:` list, data/README.md): both continue through each other (`cross`, an
/// X-junction), or `surface` ends at `other` and keeps its part on the side of `keep` (`ends_at`,
/// a T-junction: a horizon ending at a fault).
enum class IntersectionRuleKind { Cross, EndsAt };
const char* to_string(IntersectionRuleKind k);  ///< "cross", "ends_at"
/// Which side of `other` an ends_at rule keeps: the side of the point `keep`, or the side below or
/// above `other` at the crossing (the erosion rules: `{surface: U, removes: above, of: [...]}` and
/// `{stratigraphic: [oldest, ..., youngest]}`, which the reader turns into one ends_at rule per pair).
enum class KeepSide { Point, Below, Above };
struct IntersectionRule {
  IntersectionRuleKind kind = IntersectionRuleKind::Cross;
  std::string surface, other;  ///< patch names: cross [surface, other]; surface ends_at other
  Vec3 keep{};                 ///< ends_at: a point on the side of `other` where `surface` stays
  KeepSide keep_side = KeepSide::Point;
  /// Made by an erosion rule for a pair it lists: no error when the pair never crosses.
  bool implied = false;
  SourceLocation where;
};

/// An intersection curve sbrm computed (meshing/intersections.hpp), for the report.
struct DerivedIntersection {
  std::string surface_a, surface_b;  ///< the two model patches
  IntersectionRuleKind rule = IntersectionRuleKind::Cross;
  std::string ends;                           ///< ends_at: the patch that ends ("" for cross)
  std::string curve;                          ///< the derived curve's name in the model
  Vec3 from{}, to{};                          ///< its end points [m]
  std::array<std::string, 2> from_on, to_on;  ///< the model curves each end lies on (of a, of b)
  double length_m = 0;
  double max_distance_m = 0;  ///< of the polyline to the two smooth surfaces
  bool exact = true;          ///< the end points are the exact crossing points (no rounding)
  SourceLocation where;       ///< the rule that resolved it
};

struct RegionDef {
  std::string name;
  Vec3 seed;                         ///< a point strictly inside the region [m]
  double porosity = 0.2;             ///< [-]
  double kh_md = 100;                ///< horizontal permeability [mD]
  double kv_kh = 0.1;                ///< vertical over horizontal permeability [-]
  double max_volume = 0;             ///< maximum tet volume in this region [m^3]; 0 = none
  std::optional<double> initial_sw;  ///< initial water saturation here (else simulation.initial_sw)
  SourceLocation where;
  SourceLocation max_volume_where;  ///< where max_volume is given (else the region's entry)
};

/// Bounds on the work a model may ask for, checked on estimates from the options before any work
/// (mesh.max_points, mesh.max_tets: data/README.md). The defaults suit a 2-core, 24 GiB machine;
/// both may be raised up to kMaxCount (32-bit indices).
struct WorkBounds {
  static constexpr double kMaxCount = 2e9;
  double max_points = 5e6;  ///< curve samples + patch grid points + side points + well nodes
  double max_tets = 2e7;    ///< tets (TetGen needs about 0.5 to 1 KiB per tet)
};

enum class WellKind { Injector, Producer };
/// How a well enters the flow: `peaceman` (the default) through a well index per node, under
/// rate or bottom-hole-pressure control; `dirichlet` (the paper's) its nodes held at `pressure`.
enum class WellModelKind { Peaceman, Dirichlet };

struct WellDef {
  std::string name;
  WellKind kind = WellKind::Producer;
  std::vector<Vec3> polyline;       ///< trajectory as a polyline, or
  std::optional<NurbsCurve> curve;  ///< trajectory as a NURBS curve
  WellModelKind model = WellModelKind::Peaceman;
  /// [bar]: a Dirichlet well's node pressure; a Peaceman well's bottom-hole pressure: its target
  /// without a rate, else its limit (an injector's maximum, a producer's minimum). NaN = none.
  double pressure_bar = std::numeric_limits<double>::quiet_NaN();
  /// [m^3/day]: an injector's water rate, a producer's liquid rate (Peaceman). NaN = none.
  double rate_m3_day = std::numeric_limits<double>::quiet_NaN();
  bool surface_rate = true;  ///< rate_basis: surface (default) or reservoir volumes
  double radius_m = 0.1;     ///< well radius [m]
  double skin = 0;           ///< skin factor [-]
  SourceLocation where;
};

/// Bounds of the model values a finite, bounded simulation can take (the reader refuses others).
inline constexpr double kMaxEndTime = 3.2e12;   ///< s: 100,000 years
inline constexpr double kMaxPressureBar = 1e5;  ///< bar: 10 GPa
inline constexpr double kMaxRateM3Day = 1e8;    ///< m^3/day

struct SimulationOptions {
  double end_time_s = 0;               ///< simulated time [s]; 0 = not set
  double viscosity_water_cp = 1.0;     ///< [cP]
  double viscosity_oil_cp = 1.0;       ///< [cP]
  double swi = 0.2;                    ///< irreducible water saturation S_iw [-]
  double brooks_corey_lambda = 2.0;    ///< pore-size index; 2 gives the paper's eqs. (8)-(9) [-]
  double initial_sw = 0.2;             ///< initial water saturation [-] (default: swi)
  bool fixed_pressure = false;         ///< solve pressure once and keep it (the paper's model run)
  std::string inflow_surface;          ///< surface through which water enters at inflow_velocity; "" = none
  double inflow_velocity = 0;          ///< Darcy velocity of the inflow [m/s]
  std::string outlet_surface;          ///< surface held at outlet_pressure_bar; "" = none
  double outlet_pressure_bar = 0;      ///< [bar]
  double cfl = 0.9;                    ///< fraction of the stable explicit step taken, (0, 1]
  int outputs = 10;                    ///< solution snapshots written (solution.pvd), >= 1
  std::string linear_solver = "auto";  ///< pressure solver: auto | amg | cg | ldlt (see solver/impes.hpp)
  std::string transport =
      "second_order";  ///< saturation scheme: first_order | second_order (solver/transport.hpp)
  std::string time_stepping = "adaptive";  ///< explicit | adaptive | implicit (solver/transport.hpp)
  double implicit_below = 0.1;  ///< adaptive: implicit below this fraction of the median throughput time
  double max_saturation_change = 0.2;              ///< implicit: the largest S_w change of a step
  double fvf_water = 1.0, fvf_oil = 1.0;           ///< formation volume factors B_w, B_o [rm^3/sm^3]
  bool gravity = false;                            ///< gravity in the flow (z up)
  double density_water = 1000, density_oil = 800;  ///< [kg/m^3]
  double capillary_entry_bar = 0;        ///< Brooks-Corey entry pressure [bar]; 0 = no capillary pressure
  double capillary_max_bar = 0;          ///< the cap of p_c [bar] (default: p_c at S_e = 0.01)
  double breakthrough_water_cut = 0.01;  ///< the water cut that marks breakthrough
  int max_steps = 1000000;         ///< the bound on the run's time steps (checked ahead, on the estimate)
  SourceLocation max_steps_where;  ///< where max_steps is given (else the simulation block)
  bool transport_given = false, time_stepping_given = false;  ///< set in the file (not defaults)
  SourceLocation where;                                       ///< the simulation block in the file
};

struct Model {
  std::string file;  ///< the file it was read from
  std::string name;
  std::string description;
  BBox3 box;  ///< the vertical sides are x = min.x, max.x, y = min.y, max.y [m]
  std::vector<CurveDef> curves;
  std::vector<PatchDef> patches;
  std::vector<RegionDef> regions;
  std::vector<WellDef> wells;
  std::vector<IntersectionRule> intersection_rules;  ///< as the file gives them
  /// Filled by resolve_intersections (meshing/intersections.hpp), which also cuts the patches.
  std::vector<DerivedIntersection> intersections;
  bool intersections_resolved = false;
  MeshOptions mesh;
  SimulationOptions simulation;
  WorkBounds bounds;
  /// What the reader accepts but a user should hear about (a curve no patch uses), located.
  std::vector<Diagnostic> warnings;

  Index find_curve(const std::string& name) const;  ///< kNone if there is none
  /// Target edge length in effect [m].
  double edge_length() const;
  /// Well node spacing in effect [m].
  double well_spacing() const;
};

/// The tets the regions' own max_volume options imply, once the exact region volumes are known
/// (the PLC): a problem located at the region's max_volume when the estimate exceeds
/// bounds.max_tets, else std::nullopt. `volumes` holds one volume per region [m^3].
std::optional<Diagnostic> region_tets_over_bound(const Model& m, const std::vector<double>& volumes);

/// Reads and validates a model file (YAML, or JSON). Throws InvalidInput carrying every problem
/// found, each with the file, line and column, the object and what was expected.
Model read_model(const std::string& path);
/// Same, from text in memory; `file` is the name used in messages.
Model parse_model(const std::string& text, const std::string& file);

}  // namespace sbrm
