find_package(benchmark REQUIRED)
add_executable(sbrm_bench nurbs_bench.cpp coons_bench.cpp)
target_link_libraries(sbrm_bench PRIVATE sbrm::core benchmark::benchmark benchmark::benchmark_main)
# Benchmarks are measurements, not tests: `make bench` runs them (they are built with the tests).
add_executable(sbrm_pressure_bench pressure_bench.cpp)
target_link_libraries(sbrm_pressure_bench PRIVATE sbrm::core sbrm::meshing sbrm::solver Eigen3::Eigen
                      benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(sbrm_pressure_bench PRIVATE SBRM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_compile_options(sbrm_pressure_bench PRIVATE -Wno-shadow)
# One explicit transport step per scheme against its memory-traffic bound (issue 14).
add_executable(sbrm_transport_bench transport_bench.cpp)
target_link_libraries(sbrm_transport_bench PRIVATE sbrm::core sbrm::solver benchmark::benchmark
                      benchmark::benchmark_main)

# CGAL's Tetrahedral_remeshing on a TetGen mesh (issue 13's evaluation of it beside the improvement
# stage): a heavy CGAL translation unit, so only on demand.
option(SBRM_BUILD_CGAL_REMESH_BENCH "Build test/bench/cgal_remesh_bench.cpp (CGAL Tetrahedral_remeshing)" OFF)
if(SBRM_BUILD_CGAL_REMESH_BENCH)
  find_package(CGAL REQUIRED)
  add_executable(sbrm_cgal_remesh_bench cgal_remesh_bench.cpp)
  target_link_libraries(sbrm_cgal_remesh_bench PRIVATE sbrm::core sbrm::solver CGAL::CGAL)
endif()

# The exact PLC check alone, its phases (test/bench/plc_check_vs_tetgen.sh runs it beside tetgen -d).
add_executable(sbrm_plc_check_bench plc_check_bench.cpp)
target_link_libraries(sbrm_plc_check_bench PRIVATE sbrm::core sbrm::meshing fmt::fmt)
