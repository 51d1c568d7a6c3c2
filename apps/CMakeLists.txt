# sbrm batch's manifest, workers and summaries: a library of their own so that tests link them.
add_library(sbrm_batch STATIC batch_manifest.cpp batch_sweep.cpp batch_worker.cpp batch_summary.cpp)
target_include_directories(sbrm_batch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sbrm_batch PUBLIC sbrm::core sbrm::meshing nlohmann_json::nlohmann_json PRIVATE yaml-cpp fmt::fmt
                      sbrm_warnings)
target_compile_definitions(sbrm_batch PRIVATE SBRM_VERSION="${PROJECT_VERSION}")

add_executable(sbrm main.cpp commands.cpp pipeline.cpp failure.cpp meshers.cpp report_json.cpp mesh_command.cpp
               compare_command.cpp simulate_stage.cpp batch.cpp)
target_link_libraries(sbrm PRIVATE sbrm::core sbrm::meshing sbrm::solver sbrm_batch CLI11::CLI11
                      nlohmann_json::nlohmann_json Threads::Threads sbrm_warnings)
target_compile_definitions(sbrm PRIVATE SBRM_VERSION="${PROJECT_VERSION}")
if(SBRM_WITH_CGAL_MESH3)
  target_link_libraries(sbrm PRIVATE sbrm::cgal_mesh3)
endif()
option(SBRM_SANITIZE "A sanitizer build (the asan preset): sanitizer reports end sbrm with exit code 86" OFF)
if(SBRM_SANITIZE)
  target_sources(sbrm PRIVATE sanitizer_options.cpp)
endif()
