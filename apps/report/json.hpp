#pragma once
/// \file json.hpp
/// The report.json pieces, in one place: every command that writes a report builds it from these.

#include <nlohmann/json.hpp>
#include <vector>

#include "apps/stages/meshers.hpp"
#include "core/quality.hpp"
#include "meshing/conformity.hpp"
#include "meshing/surface_fidelity.hpp"
#include "solver/cvfem.hpp"

namespace sbrm::app {

nlohmann::ordered_json quality_json(const MeshQuality& q);
/// report.json's "mesh": counts, region volumes against the exact PLC volumes, slivers, wells, time, memory.
nlohmann::ordered_json mesh_json(const MesherRun& run, const Assessment& a, const Model& m,
                                 const PlacedWells& wells);
nlohmann::ordered_json fidelity_json(const std::vector<SurfaceFidelity>& f, double facet_distance);
/// "conformity": ok, tolerances, per surface (when `per_surface`).
nlohmann::ordered_json conformity_json(const Assessment& a, bool per_surface);
/// "exactness": the verdict of mesh_exactness (meshing/conformity.hpp).
nlohmann::ordered_json exactness_json(const Assessment& a);
/// "dual" of a mesh alone: the wrong-sign edges for an isotropic unit K, the control volumes.
nlohmann::ordered_json dual_json(const DualFigures& d);

}  // namespace sbrm::app
