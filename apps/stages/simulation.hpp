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
#include "solver/buckley_leverett.hpp"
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

/// Buckley-Leverett: the model is a 1D displacement from an inflow face to an outlet face (no wells).
bool is_buckley_leverett(const Model& m);
/// Its analytical solution along x, for the problem's fluids.
BuckleyLeverett buckley_leverett_case(const Model& m, const FlowProblem& pb);

}  // namespace sbrm::app
