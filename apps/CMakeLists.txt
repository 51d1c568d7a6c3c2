# The top layer, in four folders that show the pipeline:
#   stages/  the stage functions the commands chain (surface stages, mesh stage and assessment,
#            simulation): the library sbrm_stages, shared by the command line and the Python module
#   report/  what the stages' results become for a reader: report.json serialisers, the SVG
#            pictures, the run pages, the simulation's files (the library sbrm_report)
#   cli/     the command line only (the executable sbrm)
#   batch/   many runs: manifest, sweep, worker, summary (the library sbrm_batch) and the driver

# The stage functions the commands chain (surface stages, meshers and assessment, simulation):
# value types in, value types out; nothing of the report.
add_library(sbrm_stages STATIC stages/pipeline.cpp stages/meshers.cpp stages/simulation.cpp)
add_library(sbrm::stages ALIAS sbrm_stages)
target_include_directories(sbrm_stages PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbrm_stages PUBLIC sbrm::core sbrm::meshing sbrm::solver nlohmann_json::nlohmann_json
                      PRIVATE Threads::Threads sbrm_warnings)
target_compile_definitions(sbrm_stages PRIVATE SBRM_VERSION="${PROJECT_VERSION}")
if(SBRM_WITH_CGAL_MESH3)
  target_link_libraries(sbrm_stages PUBLIC sbrm::cgal_mesh3)
endif()

# What the stages' results become for a reader: report.json's sections, the pictures, the run pages,
# the simulation's files. The command line and the Python module link it.
add_library(sbrm_report STATIC report/json.cpp report/pictures.cpp report/run_page.cpp
                               report/simulation_outputs.cpp)
add_library(sbrm::report ALIAS sbrm_report)
target_link_libraries(sbrm_report PUBLIC sbrm::stages PRIVATE sbrm_warnings)
target_compile_definitions(sbrm_report PRIVATE SBRM_VERSION="${PROJECT_VERSION}")

if(NOT SBRM_BUILD_APPS)
  return()  # the Python module alone: the stages and the report, no command line, no batch
endif()

# sbrm batch's manifest, workers and summaries: a library of their own so that tests link them.
add_library(sbrm_batch STATIC batch/manifest.cpp batch/sweep.cpp batch/worker.cpp batch/summary.cpp)
target_include_directories(sbrm_batch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbrm_batch PUBLIC sbrm::core sbrm::meshing nlohmann_json::nlohmann_json PRIVATE yaml-cpp fmt::fmt
                      sbrm_warnings)
target_compile_definitions(sbrm_batch PRIVATE SBRM_VERSION="${PROJECT_VERSION}")

# The executable stays build/apps/sbrm (the Makefile, the tests and the docs name that path).
add_executable(sbrm cli/main.cpp cli/commands.cpp cli/failure.cpp cli/mesh_command.cpp cli/compare_command.cpp
                    batch/driver.cpp)
target_link_libraries(sbrm PRIVATE sbrm::report sbrm_batch CLI11::CLI11 nlohmann_json::nlohmann_json
                      Threads::Threads sbrm_warnings)
target_compile_definitions(sbrm PRIVATE SBRM_VERSION="${PROJECT_VERSION}")
option(SBRM_SANITIZE "A sanitizer build (the asan preset): sanitizer reports end sbrm with exit code 86" OFF)
if(SBRM_SANITIZE)
  target_sources(sbrm PRIVATE cli/sanitizer_options.cpp)
endif()
