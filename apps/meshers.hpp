#pragma once
/// \file meshers.hpp
/// The two volume meshers behind one result type, and the report.json pieces every command that
/// meshes shares (sbrm mesh/run/simulate, sbrm compare).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/quality.hpp"
#include "core/tet_mesh.hpp"
#include "meshing/plc.hpp"
#include "meshing/surface_fidelity.hpp"
#include "meshing/wells.hpp"

namespace sbrm {
struct CgalMeshOptions;
namespace app {

struct MesherRun {
  TetMesh mesh;
  std::string mesher;   ///< "tetgen" or "cgal"
  std::string label;    ///< "TetGen" or "CGAL"
  std::string options;  ///< the switches or the criteria
  double seconds = 0, peak_rss_mb = 0;
  double facet_distance = 0;  ///< CGAL's surface approximation bound [m]; 0 for TetGen (exact)
  bool parallel = false;
  std::vector<std::vector<Index>> well_nodes;  ///< per well, per well node: the mesh node
  double well_snap_m = 0;  ///< CGAL: largest distance from a well node to the mesh node it went to
  long restricted_facets_off_boundary = 0,
       faces_labelled_by_neighbours = 0;  ///< CGAL (cgal_mesh3_backend.hpp)
};

/// TetGen on the PLC with the wells inserted; max_volume_scale scales the model's -a bounds.
MesherRun run_tetgen(const Model& m, const Plc& plc_with_wells, const PlacedWells& wells,
                     double max_volume_scale = 1.0);
/// CGAL Mesh_3 on the PLC (wells go to the nearest mesh nodes); options default to the model's.
MesherRun run_cgal(const Model& m, const Plc& plc, const PlacedWells& wells,
                   const CgalMeshOptions* options = nullptr);

nlohmann::ordered_json quality_json(const MeshQuality& q);
/// report.json's "mesh": counts, region volumes against the exact PLC volumes, slivers, wells, time, memory.
nlohmann::ordered_json mesh_json(const MesherRun& run, const Plc& plc, const MeshQuality& q, const Model& m,
                                 const PlacedWells& wells, double& worst_volume_rel_error);
nlohmann::ordered_json fidelity_json(const std::vector<SurfaceFidelity>& f, double facet_distance);

}  // namespace app
}  // namespace sbrm
