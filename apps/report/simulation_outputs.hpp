#pragma once
/// \file simulation_outputs.hpp
/// The simulation stage with its files: apps/stages/simulation's run, then solution.pvd (+ a VTU
/// per snapshot), production.csv/.svg, profile.csv and profile.svg, and the progress on stderr.

#include <nlohmann/json.hpp>
#include <vector>

#include "apps/stages/simulation.hpp"
#include "core/io/output_dir.hpp"

namespace sbrm::app {

/// Runs the simulation on the mesh; writes solution.pvd (+ VTUs), profile.csv and, for a
/// Buckley-Leverett case, profile.svg into `out`; returns the report's "simulation" section and,
/// when `final_sw` is given, the water saturation per node at the end. Unless `quiet`, a run
/// longer than a few seconds shows its progress on stderr: simulated time and its fraction,
/// steps, elapsed and estimated time left; refreshed in place on a terminal, a line per tenth of
/// the simulated time otherwise.
nlohmann::ordered_json simulate_stage(const Model& m, const TetMesh& tm,
                                      const std::vector<std::vector<Index>>& well_nodes, OutputDir& out,
                                      nlohmann::ordered_json& timings,
                                      std::vector<double>* final_sw = nullptr, bool quiet = false);

}  // namespace sbrm::app
