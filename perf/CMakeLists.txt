# molten_bench: the Google Benchmark suite (docs/performance.md; run it with
# perf/run_benchmarks.sh, which builds the release preset and summarises the JSON).
file(GLOB MOLTEN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(molten_bench ${MOLTEN_BENCH_SOURCES})
target_link_libraries(molten_bench PRIVATE molten::core benchmark::benchmark molten::flags)
