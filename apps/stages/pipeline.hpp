#pragma once
/// \file pipeline.hpp
/// Stages shared by the subcommands: timing, the surface stages (sampling, surface mesh, PLC,
/// check) and how their results are reported.

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/io/tet_mesh_writers.hpp"
#include "core/model.hpp"
#include "meshing/curve_sampling.hpp"
#include "meshing/intersections.hpp"
#include "meshing/plc.hpp"
#include "meshing/plc_check.hpp"
#include "meshing/plc_geometry.hpp"
#include "meshing/surface_assembly.hpp"

namespace sbrm::app {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0);

/// What `print` writes to stdout, as text: a command's summary, printed once its folder is committed
/// and shown on its page (OUT/index.html).
template <class F>
std::string captured_stdout(F&& print) {
  std::ostringstream s;
  std::streambuf* old = std::cout.rdbuf(s.rdbuf());
  try {
    print();
  } catch (...) {
    std::cout.rdbuf(old);
    throw;
  }
  std::cout.rdbuf(old);
  return s.str();
}

/// Prints every diagnostic as "error: ..." and a closing line; returns 1.
int report_invalid(const InvalidInput& e, const std::string& path, const char* command,
                   const std::string& written = "nothing was written");
std::string box_text(const BBox3& b);
/// The model's warnings on stderr ("warning: file:line:col: object: message").
void print_model_warnings(const Model& m);
void print_model_line(const Model& m);
/// The regions' permeabilities and porosities, per region, for the mesh writers.
RegionProperties region_properties(const Model& m);

struct SurfaceStages {
  CurveSampling sampling;
  SurfaceMesh surface;
  Plc plc;
  PlcCheckResult check;
  PlcGeometry
      geometry;  ///< the junction wedges (the bound of the smallest dihedral) and the closest approach
};

/// Sampling, surface mesh, PLC, its check and its geometry, each timed into `timings`.
SurfaceStages surface_stages(const Model& m, nlohmann::ordered_json& timings);

/// Reads and validates a model file, then resolves its crossing patches by the model's rules
/// (meshing/intersections.hpp): the model every stage after it works on. Throws InvalidInput.
/// `timings`, when given, gets "intersections_s" (the resolution; part of parse_s).
Model load_model(const std::string& path, nlohmann::ordered_json* timings = nullptr);
/// The same for a model read already (from text, or edited).
Model resolved(Model m);
/// Where a PLC problem is in the model file: a seed's problem at its region, else the first patch
/// involved, else (box sides only) the curve that comes nearest to the problem's point, with a
/// note naming that curve.
std::pair<SourceLocation, std::string> plc_problem_location(const Model& m, const SurfaceStages& st,
                                                            const PlcProblem& p);
/// PLC problems as errors, located by plc_problem_location; returns 1.
int report_plc_problems(const Model& m, const SurfaceStages& st, const char* command,
                        const std::string& written = "nothing was written");
nlohmann::ordered_json plc_json(const SurfaceStages& st);
/// report.json's "intersections": each crossing sbrm computed (the two surfaces, the rule, the
/// derived curve, its length and end points with the curves they end on, its largest distance
/// to the two surfaces, whether its ends are exact).
nlohmann::ordered_json intersections_json(const Model& m);
/// The summary's surface, PLC, regions, check and geometry lines.
void print_plc_lines(const SurfaceStages& st);
/// report.json's "geometry": the bound of the smallest dihedral angle (the smallest junction wedge),
/// every junction's smallest wedge, and the closest approach between facets that do not meet.
nlohmann::ordered_json geometry_json(const SurfaceStages& st);
/// The summary's "geometry" line: the bound and the closest approach, with where they are.
void print_geometry_line(const SurfaceStages& st);

}  // namespace sbrm::app
