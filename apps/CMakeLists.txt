add_executable(sbrm main.cpp commands.cpp pipeline.cpp mesh_command.cpp compare_command.cpp simulate_stage.cpp)
target_link_libraries(sbrm PRIVATE sbrm::core sbrm::meshing sbrm::solver CLI11::CLI11
                      nlohmann_json::nlohmann_json sbrm_warnings)
target_compile_definitions(sbrm PRIVATE SBRM_VERSION="${PROJECT_VERSION}")
