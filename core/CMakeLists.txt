add_library(sbrm_core
  error.cpp
  nurbs_curve.cpp
  nurbs_fit.cpp
  coons_patch.cpp
  model.cpp
  box_sides.cpp
  model_parser.cpp
  model_parser_curves.cpp
  model_parser_patches.cpp
  model_parser_intersections.cpp
  model_writer.cpp
  model_parser_regions_wells.cpp
  model_parser_options.cpp
  model_parser_bounds.cpp
  histogram.cpp
  tet_mesh.cpp
  quality.cpp
  io/output_dir.cpp
  io/text_file.cpp
  stop_signals.cpp
  io/vtu_writer.cpp
  io/tet_mesh_writers.cpp
  io/tet_mesh_readers.cpp
  io/yaml_reader.cpp
)
add_library(sbrm::core ALIAS sbrm_core)
target_include_directories(sbrm_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(sbrm_core PUBLIC cxx_std_20)
target_link_libraries(sbrm_core
  PUBLIC fmt::fmt
  PRIVATE Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json Threads::Threads sbrm_warnings)
