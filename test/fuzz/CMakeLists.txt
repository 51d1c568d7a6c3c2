# libFuzzer targets (clang only): built by test/fuzz/run.sh in build-fuzz with
# -DSBRM_BUILD_FUZZERS=ON and every library compiled with -fsanitize=fuzzer-no-link,address,undefined.
# Not part of make test; their crash inputs are replayed there (test/CMakeLists.txt).
foreach(target model_parser plc_check intersections)
  add_executable(sbrm_fuzz_${target} ${target}_fuzz.cpp)
  target_link_libraries(sbrm_fuzz_${target} PRIVATE sbrm::core sbrm::meshing)
  target_include_directories(sbrm_fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(sbrm_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(sbrm_fuzz_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The PLC-check target's exact oracle uses CGAL (Epeck).
find_package(CGAL REQUIRED)
target_link_libraries(sbrm_fuzz_plc_check PRIVATE CGAL::CGAL)
target_link_libraries(sbrm_fuzz_intersections PRIVATE CGAL::CGAL)
