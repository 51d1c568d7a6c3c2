find_package(benchmark REQUIRED)
add_executable(sbrm_bench nurbs_bench.cpp coons_bench.cpp)
target_link_libraries(sbrm_bench PRIVATE sbrm::core benchmark::benchmark benchmark::benchmark_main)
# Benchmarks are measurements, not tests: `make bench` runs them (they are built with the tests).
