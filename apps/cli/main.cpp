// sbrm: surface-based reservoir models from NURBS curves and Coons patches.
//
// Sample runs (from the repository root):
//   sbrm check data/paper/model.yaml            validate the paper's model
//   sbrm build data/paper/model.yaml -o out/p   curves.vtu, patches.vtu, report.json
//   sbrm check data/broken/unknown_key.yaml     a typo, reported with its line and a suggestion
//   sbrm surface data/curved_surface/model.yaml --patch stretched -o out/s   appendix A
//   sbrm compare data/paper/model.yaml -o out/cmp   TetGen against CGAL Mesh_3
//
// Exit codes: 0 success, 1 invalid input (every problem on stderr), 2 any other failure,
// 3 the mesher failed, 4 the simulation did not converge.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <memory>

#include "apps/batch/driver.hpp"
#include "apps/cli/commands.hpp"
#include "core/stop_signals.hpp"

namespace {

// The command line: every subcommand, its options, and where they go.
struct Cli {
  CLI::App app{"sbrm " SBRM_VERSION
               ": surface-based reservoir models from NURBS curves, Coons patches and tetrahedral meshes"};
  std::string model, out, patch, mesher = "tetgen", mesh_file, bound_model, section, write_model,
                                 formats = sbrm::app::kDefaultMeshFormats;
  bool quiet = false;
  std::vector<int> grid;
  CLI::App *check = nullptr, *build = nullptr, *surface = nullptr, *mesh = nullptr, *compare = nullptr,
           *simulate = nullptr, *run = nullptr, *quality = nullptr;
  std::unique_ptr<sbrm::app::BatchCommand>
      batch;  // sbrm batch MANIFEST -o OUT [-j N] [--task I | --gather | --emit-slurm]
  Cli();
};

Cli::Cli() {
  app.require_subcommand(1);
  app.set_version_flag("--version", SBRM_VERSION);

  check = app.add_subcommand("check", "Read and validate a model file (YAML or JSON); report every problem");
  check->add_option("MODEL", model, "model file")->required();
  check->add_option("-o,--output", out, "also write OUT/report.json (whatever the verdict)");

  build = app.add_subcommand("build",
                             "Validate, sample the curves once, build the Coons patch grids; "
                             "write OUT/curves.vtu, OUT/patches.vtu, OUT/report.json");
  build->add_option("MODEL", model, "model file")->required();
  build->add_option("-o,--output", out, "output folder (created if missing)")->required();
  build->add_option("--section", section,
                    "the vertical section of the pictures: X0,Y0,X1,Y1 (a line in plan, metres), x=X or y=Y "
                    "(default: through the first injector and the first producer)");
  build->add_option("--write-model", write_model,
                    "also write the model with its crossing patches resolved (data/README.md, intersections) "
                    "into FILE: the derived curves and the cut patches as explicit curves and patches");

  surface = app.add_subcommand(
      "surface",
      "Mesh one curved Coons patch with constrained Delaunay in parametric and in distance coordinates "
      "(paper appendix A); write both meshes and their triangle aspect-ratio histograms");
  surface->add_option("MODEL", model, "model file")->required();
  surface->add_option("--patch", patch, "name of the patch")->required();
  surface->add_option("--grid", grid, "structured grid M N (default: the patch's grid, else 61 21)")
      ->expected(2);
  surface->add_option("-o,--output", out, "output folder (created if missing)")->required();

  mesh = app.add_subcommand("mesh",
                            "Validate, build and check the PLC, place the wells, mesh with TetGen; write "
                            "mesh.vtu, mesh.msh (--formats), quality.csv/.svg, wells.csv, report.json");
  mesh->add_option("MODEL", model, "model file")->required();
  mesh->add_option("-o,--output", out, "output folder (created if missing)")->required();
  mesh->add_option("--section", section,
                   "the vertical section of the pictures: X0,Y0,X1,Y1 (a line in plan, metres), x=X or y=Y "
                   "(default: through the first injector and the first producer)");
  mesh->add_option("--mesher", mesher,
                   "tetgen (the main path) or cgal (CGAL Mesh_3, the cross-validation mesher)")
      ->check(CLI::IsMember({"tetgen", "cgal"}));
  compare = app.add_subcommand("compare",
                               "TetGen and CGAL Mesh_3 on the same PLC at matched tet counts, measured by "
                               "the same code: compare.md, compare.json, compare.svg");
  compare->add_option("MODEL", model, "model file")->required();
  compare->add_option("-o,--output", out, "output folder (created if missing)")->required();
  compare->add_option(
      "--section", section,
      "the vertical section of the pictures: X0,Y0,X1,Y1 (a line in plan, metres), x=X or y=Y "
      "(default: through the first injector and the first producer)");
  simulate = app.add_subcommand(
      "simulate",
      "Everything `mesh` does, then the CVFEM/IMPES waterflood: solution.pvd, "
      "production.csv/.svg, profile.csv, profile.svg (Buckley-Leverett cases), report.json");
  simulate->add_option("MODEL", model, "model file")->required();
  simulate->add_option("-o,--output", out, "output folder (created if missing)")->required();
  simulate->add_option(
      "--section", section,
      "the vertical section of the pictures: X0,Y0,X1,Y1 (a line in plan, metres), x=X or y=Y "
      "(default: through the first injector and the first producer)");
  simulate->add_option("--mesher", mesher, "tetgen (default) or cgal")
      ->check(CLI::IsMember({"tetgen", "cgal"}));
  simulate->add_flag("--quiet", quiet, "no progress lines on stderr during the simulation");
  run = app.add_subcommand("run",
                           "Run every stage: mesh, and simulate when the model sets simulation.end_time");
  run->add_option("MODEL", model, "model file")->required();
  run->add_option("-o,--output", out, "output folder (created if missing)")->required();
  run->add_option("--section", section,
                  "the vertical section of the pictures: X0,Y0,X1,Y1 (a line in plan, metres), x=X or y=Y "
                  "(default: through the first injector and the first producer)");
  run->add_option("--mesher", mesher, "tetgen (default) or cgal")->check(CLI::IsMember({"tetgen", "cgal"}));
  run->add_flag("--quiet", quiet, "no progress lines on stderr during the simulation");

  for (CLI::App* a : {mesh, simulate, run})
    a->add_option("--formats", formats,
                  "mesh files, comma-separated: vtu (mesh.vtu, appended raw binary) or vtu-ascii, msh "
                  "(mesh.msh, Gmsh 4.1 binary) or msh-ascii, tetgen (mesh.node/.ele/.face)")
        ->capture_default_str()
        ->check(CLI::Validator(
            [](std::string& v) -> std::string {
              try {
                sbrm::app::parse_mesh_formats(v);
              } catch (const sbrm::InvalidInput& e) {
                return e.diagnostics().empty() ? std::string(e.what()) : e.diagnostics().front().message;
              }
              return {};
            },
            "LIST"));

  quality = app.add_subcommand("quality",
                               "Measure a tet mesh written by sbrm (mesh.vtu, mesh.msh or TetGen "
                               "mesh.node/.ele): aspect ratio, dihedral angles, radius-edge, volumes");
  quality->add_option("MESH", mesh_file, "mesh file")->required();
  quality->add_option("-o,--output", out, "also write OUT/quality.csv, quality.svg, report.json");
  quality->add_option("--model", bound_model,
                      "the model the mesh is of: print the smallest dihedral angle beside its bound (the "
                      "smallest junction wedge of the model's PLC)");

  batch = std::make_unique<sbrm::app::BatchCommand>(app);
}

}  // namespace

int main(int argc, char** argv) {
  sbrm::install_stop_signals();  // before any thread: they inherit its mask
  Cli c;
  try {
    c.app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return c.app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*c.check) return sbrm::app::check(c.model, c.out);
    if (*c.build) return sbrm::app::build(c.model, c.out, c.section, c.write_model);
    if (*c.quality) return sbrm::app::quality(c.mesh_file, c.out, c.bound_model);
    using sbrm::app::MeshCommand;
    if (*c.mesh || *c.run || *c.simulate) {
      const MeshCommand command = *c.mesh  ? MeshCommand::Mesh
                                  : *c.run ? MeshCommand::Run
                                           : MeshCommand::Simulate;
      return sbrm::app::mesh(c.model, c.out, sbrm::app::parse_mesher(c.mesher), command,
                             sbrm::app::parse_mesh_formats(c.formats), c.section, c.quiet);
    }
    if (*c.compare) return sbrm::app::compare(c.model, c.out, c.section);
    if (c.batch->chosen()) return c.batch->run();
    if (*c.surface)
      return sbrm::app::surface(c.model, c.patch, c.out, c.grid.empty() ? 0 : c.grid[0],
                                c.grid.empty() ? 0 : c.grid[1]);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (...) {
    std::cerr << "error: unknown failure\n";
    return 2;
  }
  return 2;
}
