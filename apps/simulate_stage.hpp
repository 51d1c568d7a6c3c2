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
nlohmann::ordered_json simulate_stage(const Model& m, const TetMesh& tm,
                                      const std::vector<std::vector<Index>>& well_nodes, OutputDir& out,
                                      nlohmann::ordered_json& timings);

}  // namespace sbrm::app
