find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(sbrm_unit_tests
  core/nurbs_curve_test.cpp
  core/nurbs_fit_test.cpp
  core/coons_patch_test.cpp
  core/model_test.cpp
  meshing/curve_sampling_test.cpp
  meshing/plc_test.cpp
  meshing/intersections_test.cpp
  meshing/plc_check_test.cpp
  meshing/box_pairs_test.cpp
  meshing/plc_geometry_test.cpp
  meshing/cdt2_test.cpp
  meshing/tetgen_test.cpp
  meshing/child_process_test.cpp
  meshing/well_snapping_test.cpp
  meshing/mesh_improve_test.cpp
  core/quality_test.cpp
  core/mesh_io_test.cpp
  solver/buckley_leverett_test.cpp
  solver/dual_mesh_test.cpp
  solver/pressure_solver_test.cpp
  solver/fractional_flow_test.cpp
  solver/transport_test.cpp
  solver/wells_test.cpp
)
if(SBRM_WITH_HYPRE)
  target_sources(sbrm_unit_tests PRIVATE solver/amg_test.cpp)
endif()
if(SBRM_WITH_CGAL_MESH3)
  target_sources(sbrm_unit_tests PRIVATE meshing/cgal_mesh3_test.cpp)
  target_link_libraries(sbrm_unit_tests PRIVATE sbrm::cgal_mesh3)
endif()
target_link_libraries(sbrm_unit_tests PRIVATE sbrm::core sbrm::meshing sbrm::solver GTest::gmock GTest::gtest_main Eigen3::Eigen sbrm_warnings)
target_compile_definitions(sbrm_unit_tests PRIVATE SBRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sbrm_unit_tests DISCOVERY_TIMEOUT 60)

if(SBRM_BUILD_APPS)
  add_subdirectory(apps)
  add_subdirectory(opm)  # OPM Flow as the outside judge of the wells and gravity (issue 15)
endif()
if(SBRM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The fuzz targets (test/fuzz) replayed without libFuzzer on the crash inputs they found (kept as
# regressions once fixed) and on the example models: any compiler, part of make test.
foreach(target model_parser plc_check intersections)
  add_executable(sbrm_fuzz_replay_${target} fuzz/${target}_fuzz.cpp fuzz/replay_main.cpp)
  target_link_libraries(sbrm_fuzz_replay_${target} PRIVATE sbrm::core sbrm::meshing sbrm_warnings)
  target_include_directories(sbrm_fuzz_replay_${target} PRIVATE ${PROJECT_SOURCE_DIR})
endforeach()
# The PLC-check target's exact oracle uses CGAL (Epeck), whose headers trip -Wshadow/-Wpedantic.
find_package(CGAL REQUIRED)
target_link_libraries(sbrm_fuzz_replay_plc_check PRIVATE CGAL::CGAL)
set_source_files_properties(fuzz/plc_check_fuzz.cpp PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic")
target_link_libraries(sbrm_fuzz_replay_intersections PRIVATE CGAL::CGAL)
set_source_files_properties(fuzz/intersections_fuzz.cpp PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic")
add_test(NAME fuzz_regression.model_parser
         COMMAND sbrm_fuzz_replay_model_parser ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/model_parser
                 ${PROJECT_SOURCE_DIR}/data)
add_test(NAME fuzz_regression.plc_check
         COMMAND sbrm_fuzz_replay_plc_check ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/plc_check)
# The PLC check against the fuzz target's brute-force exact oracle on 1,000 random inputs (fixed
# seeds): every broad phase and quick exact test of the check must agree with it on each.
add_test(NAME fuzz_random.plc_check COMMAND sbrm_fuzz_replay_plc_check --random 1000 17)
# The crossing of two curved patches against a brute-force exact oracle and the closed-form
# surfaces on 300 random pairs of twisted bilinear patches (fixed seed).
# It prints how many resolved; a run that resolves none checks nothing (abort prints no count).
add_test(NAME fuzz_random.intersections COMMAND sbrm_fuzz_replay_intersections --random 300 24)
set_tests_properties(fuzz_random.intersections PROPERTIES
                     PASS_REGULAR_EXPRESSION "intersections: [1-9][0-9]* inputs resolved and checked"
                     FAIL_REGULAR_EXPRESSION "intersections oracle:")

# The layer order of the includes (scripts/check-layers.py, also in .ci/run), and that a planted
# upward include of each kind is caught.
find_program(SBRM_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SBRM_PYTHON3)
  find_program(SBRM_PYTHON3 python3 REQUIRED)
endif()
add_test(NAME scripts.check_layers
         COMMAND ${SBRM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_layers_test.py ${PROJECT_SOURCE_DIR})
set_tests_properties(scripts.check_layers PROPERTIES LABELS scripts TIMEOUT 60)

# The Python module's tests (pytest, Debian's python3-pytest), against the build tree's package.
if(SBRM_PYTHON AND SBRM_BUILD_APPS)
  add_test(NAME python.pytest
           COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.pytest PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SBRM_EXE=$<TARGET_FILE:sbrm>"
                       LABELS python TIMEOUT 900)
endif()
# The example study (examples/mesh_size_study.py): runs in under two minutes, its figures equal sbrm mesh's.
if(SBRM_PYTHON AND SBRM_BUILD_APPS)
  add_test(NAME examples.mesh_size_study
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/check_example_study.py $<TARGET_FILE:sbrm>
                   ${CMAKE_CURRENT_BINARY_DIR}/example_study)
  set_tests_properties(examples.mesh_size_study PROPERTIES ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
                       LABELS python TIMEOUT 300)
endif()
