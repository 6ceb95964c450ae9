# molten_bench: the Google Benchmark suite (docs/performance.md; run it with
# perf/run_benchmarks.sh, or perf/record.sh for regression tracking).
file(GLOB MOLTEN_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(molten_bench ${MOLTEN_BENCH_SOURCES})
target_link_libraries(molten_bench PRIVATE molten::core benchmark::benchmark molten::flags)

# molten_workload: the standard workload as a LAMMPS data file (perf/lammps_side_by_side.sh).
add_executable(molten_workload tools/write_workload.cpp workload.cpp)
target_link_libraries(molten_workload PRIVATE molten::core molten::flags)

# molten_tradeoff: the speed-accuracy study of docs/tradeoff.md (perf/tradeoff_study.sh).
add_executable(molten_tradeoff tools/tradeoff_study.cpp)
target_link_libraries(molten_tradeoff PRIVATE molten::core molten::flags)

# molten_bench's option handling (no timing): perf/test_bench_cli.sh.
if(MOLTEN_BUILD_TESTS)
  add_test(NAME bench_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_bench_cli.sh $<TARGET_FILE:molten_bench>)
endif()
