find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(sbrm_unit_tests
  core/nurbs_curve_test.cpp
  core/nurbs_fit_test.cpp
  core/coons_patch_test.cpp
  core/model_test.cpp
  meshing/curve_sampling_test.cpp
  meshing/plc_test.cpp
  meshing/cdt2_test.cpp
  meshing/tetgen_test.cpp
  core/quality_test.cpp
  solver/buckley_leverett_test.cpp
  solver/dual_mesh_test.cpp
)
if(SBRM_WITH_HYPRE)
  target_sources(sbrm_unit_tests PRIVATE solver/amg_test.cpp)
endif()
if(SBRM_WITH_CGAL_MESH3)
  target_sources(sbrm_unit_tests PRIVATE meshing/cgal_mesh3_test.cpp)
endif()
target_link_libraries(sbrm_unit_tests PRIVATE sbrm::core sbrm::meshing sbrm::solver GTest::gmock GTest::gtest_main Eigen3::Eigen sbrm_warnings)
target_compile_definitions(sbrm_unit_tests PRIVATE SBRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(sbrm_unit_tests DISCOVERY_TIMEOUT 60)

if(SBRM_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SBRM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
