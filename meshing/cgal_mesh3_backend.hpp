#pragma once
/// \file cgal_mesh3_backend.hpp
/// The cross-validation mesher: CGAL Mesh_3 on the PLC as a Polyhedral_complex_mesh_domain_3
/// (one patch per model surface and pair of regions on its sides), with the patch borders (the
/// intersection curves, the box edges) protected as features. Runs in a forked child with a time
/// limit, like TetGen. CGAL's headers stay in the .cpp.

#include <string>

#include "core/mesh_options.hpp"
#include "core/tet_mesh.hpp"
#include "meshing/plc.hpp"

namespace sbrm {

/// The criteria actually used (sizes resolved from the target edge length).
struct CgalCriteria {
  double edge_size = 0, facet_size = 0, facet_distance = 0, facet_angle = 25, cell_size = 0,
         cell_radius_edge = 3;
};

CgalCriteria cgal_criteria(const CgalMeshOptions& o, double target_edge_length);

struct CgalRun {
  TetMesh mesh;
  CgalCriteria criteria;
  std::string description;  ///< criteria and optimisers, for report.json
  double seconds = 0;       ///< wall time of the child process
  double peak_rss_mb = 0;   ///< its peak resident memory [MiB]
  bool parallel = false;    ///< TBB parallel meshing was used
  int patches = 0;          ///< patches of the polyhedral complex
  // The mesh's surface faces are the boundaries between subdomains; Mesh_3's restricted facets
  // carry the surface ids. Where the two differ (near sharp features):
  long restricted_facets_off_boundary = 0;  ///< restricted facets that are no subdomain boundary (dropped)
  long faces_labelled_by_neighbours =
      0;                      ///< boundary faces that are no restricted facet (labelled across an edge)
  long faces_unlabelled = 0;  ///< boundary faces no label reached (left out of the faces)
};

/// True when this build links TBB for CGAL's parallel meshing.
bool cgal_parallel_available();

/// Meshes the PLC. The tets carry the PLC's region indices, the faces its surface indices.
/// Throws MeshingFailed on a failure, a crash or the time limit, in the model's words.
CgalRun cgal_mesh(const Plc& plc, const CgalMeshOptions& options, double target_edge_length);

}  // namespace sbrm
