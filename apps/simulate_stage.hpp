#pragma once
/// \file simulate_stage.hpp
/// The simulation stage: boundary conditions from the model, dual mesh, IMPES, outputs.

#include <nlohmann/json.hpp>
#include <vector>

#include "apps/pipeline.hpp"
#include "core/io/output_dir.hpp"
#include "core/model.hpp"
#include "core/tet_mesh.hpp"

namespace sbrm::app {

/// Runs the simulation on the mesh; writes solution.pvd (+ VTUs), profile.csv and, for a
/// Buckley-Leverett case, profile.svg into `out`; returns the report's "simulation" section.
/// Unless `quiet`, a run longer than a few seconds shows its progress on stderr: simulated time
/// and its fraction, steps, elapsed and estimated time left; refreshed in place on a terminal,
/// a line per tenth of the simulated time otherwise.
nlohmann::ordered_json simulate_stage(const Model& m, const TetMesh& tm,
                                      const std::vector<std::vector<Index>>& well_nodes, OutputDir& out,
                                      nlohmann::ordered_json& timings, bool quiet = false);

}  // namespace sbrm::app
