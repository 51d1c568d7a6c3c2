#pragma once
/// \file simulation.hpp
/// The simulation stage: boundary conditions from the model, dual mesh, IMPES, outputs.

#include <functional>
#include <nlohmann/json.hpp>
#include <vector>

#include "apps/stages/pipeline.hpp"
#include "core/io/output_dir.hpp"
#include "core/model.hpp"
#include "core/tet_mesh.hpp"
#include "solver/dual_mesh.hpp"
#include "solver/impes.hpp"

namespace sbrm::app {

struct BoundaryCounts {
  size_t outlet_nodes = 0, inflow_nodes = 0;
  double inflow_area = 0;
};

/// A simulation on a mesh, without files: the dual mesh, the flow problem the model gives (K,
/// porosity, the wells' and the outlet's pressures, the inflow), the result and the report's
/// "simulation" section (with its "dual").
struct SimulationRun {
  DualMesh dual;
  FlowProblem problem;
  BoundaryCounts counts;
  std::vector<std::vector<Index>> well_nodes;
  FlowResult result;
  nlohmann::ordered_json report;
};
/// The dual mesh and the flow problem; throws InvalidInput when the model sets no simulated time.
SimulationRun prepare_simulation(const Model& m, const TetMesh& tm,
                                 const std::vector<std::vector<Index>>& well_nodes,
                                 nlohmann::ordered_json& timings);
/// IMPES to the end time (`snapshot` at each output time), then run.result and run.report.
void run_simulation(SimulationRun& run, const Model& m, const TetMesh& tm, nlohmann::ordered_json& timings,
                    const std::function<void(const FlowSnapshot&)>& snapshot = {});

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
