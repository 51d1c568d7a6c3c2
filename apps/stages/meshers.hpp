#pragma once
/// \file meshers.hpp
/// The two volume meshers behind one stage, and one assessment of their meshes: what every command
/// that meshes (sbrm mesh/simulate/run, sbrm compare) does between the PLC and the writers.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "apps/stages/pipeline.hpp"
#include "core/model.hpp"
#include "core/quality.hpp"
#include "core/tet_mesh.hpp"
#include "meshing/conformity.hpp"
#include "meshing/mesh_improve.hpp"
#include "meshing/plc.hpp"
#include "meshing/surface_fidelity.hpp"
#include "meshing/wells.hpp"
#include "solver/cvfem.hpp"

namespace sbrm {
struct CgalMeshOptions;
namespace app {

enum class Mesher { TetGen, Cgal };
const char* to_string(Mesher m);  ///< "tetgen", "cgal" (command line, report.json, batch manifests)
const char* label(Mesher m);      ///< "TetGen", "CGAL"
/// Throws InvalidInput naming the choices for any other text.
Mesher parse_mesher(std::string_view s);
/// True when this sbrm was built with CGAL Mesh_3 (SBRM_WITH_CGAL_MESH3).
bool cgal_mesh3_built();

struct MesherRun {
  TetMesh mesh;
  Mesher mesher = Mesher::TetGen;
  std::string options;  ///< the switches or the criteria
  double seconds = 0, peak_rss_mb = 0;
  double facet_distance = 0;  ///< CGAL's surface approximation bound [m]; 0 for TetGen (exact)
  bool parallel = false;
  std::vector<std::vector<Index>> well_nodes;  ///< per well, per well node: the mesh node
  double well_snap_m = 0;  ///< CGAL: largest distance from a well node to the mesh node it went to
  std::int64_t restricted_facets_off_boundary = 0,
               faces_labelled_by_neighbours = 0;  ///< CGAL (cgal_mesh3_backend.hpp)
};

/// TetGen on the PLC with the wells inserted; max_volume_scale scales the model's -a bounds.
MesherRun run_tetgen(const Model& m, const Plc& plc_with_wells, const PlacedWells& wells,
                     double max_volume_scale = 1.0);
/// CGAL Mesh_3 on the PLC (wells go to the nearest mesh nodes); options default to the model's.
MesherRun run_cgal(const Model& m, const Plc& plc, const PlacedWells& wells,
                   const CgalMeshOptions* options = nullptr);

/// The volume mesh of a model: the wells placed (TetGen: their crossings inserted into the PLC),
/// the mesher run, the mesh's invariants checked, the improvement stage (TetGen, mesh.improve).
struct MeshStage {
  Plc plc;  ///< the PLC the mesh conforms to (TetGen's: with the well crossings)
  PlacedWells wells;
  MesherRun run;                       ///< the mesh that is written: the improved one where the stage ran
  std::optional<TetMesh> mesher_mesh;  ///< the mesher's own mesh, when the improvement stage ran
  ImproveStats improve;
};
/// `while_improving`, when the improvement stage runs: called on another thread while it runs, with
/// the stage's mesher_mesh, plc and wells set (and run.mesh being improved: not to be read).
MeshStage mesh_stage(const Model& m, const SurfaceStages& st, Mesher mesher, nlohmann::ordered_json& timings,
                     const std::function<void(const MeshStage&)>& while_improving = {});

/// The mesh's median-dual figures that CVFEM feels: the wrong-sign edges for an isotropic unit
/// permeability (no M-matrix there) and the control volumes (the explicit time step scales with
/// the smallest).
struct DualFigures {
  WrongSignEdges wrong_sign;
  double cv_min = 0, cv_median = 0;  ///< [m^3]
  Vec3 cv_min_at;                    ///< the node of the smallest control volume
  size_t cv_below_median_100 = 0;    ///< control volumes below 1/100 of the median
};
DualFigures dual_figures(const TetMesh& mesh);

/// Everything measured on a mesh, by the same code for every command.
struct Assessment {
  MeshQuality quality;
  std::vector<double> exact_volume;  ///< per region: the exact PLC volume [m^3]
  ConformityTolerance tolerance;
  Conformity conformity;
  MeshExactness exactness;
  bool exact_mesher = true;               ///< the mesher keeps the PLC (TetGen): exactness is a verdict
  std::vector<SurfaceFidelity> fidelity;  ///< when asked for (CGAL; compare)
  std::optional<DualFigures> dual;        ///< when asked for (AssessOptions::wrong_sign_edges)
  size_t slivers = 0;                     ///< tets with a dihedral angle below 5 degrees
  double max_hausdorff() const;
};
struct AssessOptions {
  bool fidelity = false;
  bool wrong_sign_edges = false;
};
/// `plc`: the PLC the mesh was made from (its exact volumes, its facets for the conformity).
Assessment assess(const MesherRun& run, const Plc& plc, const Model& m, const AssessOptions& what,
                  nlohmann::ordered_json* timings = nullptr);

}  // namespace app
}  // namespace sbrm
