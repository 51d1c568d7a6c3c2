# sbrm batch's manifest, workers and summaries: a library of their own so that tests link them.
add_library(sbrm_batch STATIC batch_manifest.cpp batch_sweep.cpp batch_worker.cpp batch_summary.cpp)
target_include_directories(sbrm_batch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbrm_batch PUBLIC sbrm::core sbrm::meshing nlohmann_json::nlohmann_json PRIVATE yaml-cpp fmt::fmt
                      sbrm_warnings)
target_compile_definitions(sbrm_batch PRIVATE SBRM_VERSION="${PROJECT_VERSION}")

# The stage functions the commands chain (surface stages, meshers, assessment, simulation, reports,
# pictures, the run pages): a library of their own, shared by the command line and the Python module.
add_library(sbrm_stages STATIC pipeline.cpp meshers.cpp report_json.cpp simulate_stage.cpp pictures.cpp run_page.cpp)
add_library(sbrm::stages ALIAS sbrm_stages)
target_include_directories(sbrm_stages PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbrm_stages PUBLIC sbrm::core sbrm::meshing sbrm::solver nlohmann_json::nlohmann_json
                      PRIVATE Threads::Threads sbrm_warnings)
target_compile_definitions(sbrm_stages PRIVATE SBRM_VERSION="${PROJECT_VERSION}")
if(SBRM_WITH_CGAL_MESH3)
  target_link_libraries(sbrm_stages PUBLIC sbrm::cgal_mesh3)
endif()

add_executable(sbrm main.cpp commands.cpp failure.cpp mesh_command.cpp compare_command.cpp batch.cpp)
target_link_libraries(sbrm PRIVATE sbrm::stages sbrm_batch CLI11::CLI11 nlohmann_json::nlohmann_json
                      Threads::Threads sbrm_warnings)
target_compile_definitions(sbrm PRIVATE SBRM_VERSION="${PROJECT_VERSION}")
option(SBRM_SANITIZE "A sanitizer build (the asan preset): sanitizer reports end sbrm with exit code 86" OFF)
if(SBRM_SANITIZE)
  target_sources(sbrm PRIVATE sanitizer_options.cpp)
endif()
