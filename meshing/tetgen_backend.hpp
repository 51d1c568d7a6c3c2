#pragma once
/// \file tetgen_backend.hpp
/// Tetrahedral meshing of a PLC with TetGen 1.5 through its library API (tetgenio), run in a
/// child process so that an abort() or a crash inside TetGen becomes a MeshingFailed error with
/// a clear message, and a run that exceeds its time limit is stopped. tetgen.h stays in the .cpp.

#include <string>
#include <vector>

#include "core/mesh_options.hpp"
#include "core/tet_mesh.hpp"
#include "meshing/plc.hpp"

namespace sbrm {

/// TetGen's switches are the model file's mesh.tetgen options (core/mesh_options.hpp), each
/// documented where tetgen_switches() builds the string.
using TetgenOptions = TetgenMeshOptions;

/// What goes to TetGen besides the PLC.
struct TetgenExtras {
  std::vector<Vec3> points;        ///< isolated points (well nodes): in the PLC's point list, on no facet
  std::vector<int> point_well;     ///< per extra point: well index
  std::vector<double> point_size;  ///< optional, per PLC point then per extra point: target edge length
                                   ///< at that point [m] (TetGen -m with point metrics); empty = none
  std::vector<double> region_max_volume;  ///< optional, per region: maximum tet volume [m^3]; 0 = none
};

struct TetgenRun {
  TetMesh mesh;
  std::string switches;    ///< the switch string passed to tetrahedralize()
  double seconds = 0;      ///< wall time of the TetGen call (child process)
  double peak_rss_mb = 0;  ///< peak resident memory of the child process [MiB]
};

/// The switch string for these options ("pq1.5/10AQ" and so on).
std::string tetgen_switches(const TetgenOptions& o, bool sizing, bool regional_volume);

/// Meshes the PLC. The tets carry the PLC's region indices, the faces its surface indices, the
/// points the well indices of the extra points. Throws MeshingFailed with TetGen's error in the
/// model's words (for a self-intersection: which surfaces, and where, from check_plc).
TetgenRun tetgen_mesh(const Plc& plc, const TetgenExtras& extras, const TetgenOptions& options);

/// The meaning of TetGen's error codes (terminatetetgen() in tetgen.h).
std::string tetgen_error_meaning(int code);

}  // namespace sbrm
