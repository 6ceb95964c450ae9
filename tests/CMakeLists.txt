# Tests that run OpenMP code are registered at 1, 2, 3 and 4 threads.
set(MOLTEN_TEST_THREADS 1 2 3 4)

molten_add_test(test_tolerance SOURCES test_tolerance.cpp)
molten_add_test(test_pair_formulas SOURCES test_pair_formulas.cpp)
molten_add_test(test_simd SOURCES test_simd.cpp)
molten_add_test(test_store_and_lattice SOURCES test_store_and_lattice.cpp)
molten_add_test(test_neighbours SOURCES test_neighbours.cpp THREADS ${MOLTEN_TEST_THREADS})
molten_add_test(test_parallel_vs_reference SOURCES test_parallel_vs_reference.cpp THREADS ${MOLTEN_TEST_THREADS})
molten_add_test(test_thread_independence SOURCES test_thread_independence.cpp)
molten_add_test(test_energy SOURCES test_energy.cpp)
molten_add_test(test_heat SOURCES test_heat.cpp THREADS 1 2)
molten_add_test(test_integrator SOURCES test_integrator.cpp THREADS 1 2)
molten_add_test(test_render SOURCES test_render.cpp)
molten_add_test(test_io SOURCES test_io.cpp)
molten_add_test(test_scenes SOURCES test_scenes.cpp)
molten_add_test(test_checkpoint SOURCES test_checkpoint.cpp)
molten_add_test(test_scene_reader SOURCES test_scene_reader.cpp)
molten_add_test(test_objects SOURCES test_objects.cpp)

# The program end to end.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:molten> ${PROJECT_SOURCE_DIR}/scenes)
molten_add_test(test_analysis SOURCES test_analysis.cpp)
molten_add_test(test_validity SOURCES test_validity.cpp)
molten_add_test(test_extended_physics SOURCES test_extended_physics.cpp THREADS ${MOLTEN_TEST_THREADS})
molten_add_test(test_model_physics SOURCES test_model_physics.cpp THREADS 1)
molten_add_test(test_extremes SOURCES test_extremes.cpp THREADS 1 2)
molten_add_test(test_precision SOURCES test_precision.cpp THREADS 1 2)
molten_add_test(test_presets SOURCES test_presets.cpp)
molten_add_test(test_stability_extremes SOURCES test_stability_extremes.cpp THREADS 1 2)
# The cluster-pair study of perf/ (docs/performance.md), against the reference.
molten_add_test(test_cluster_study
  SOURCES test_cluster_study.cpp ${PROJECT_SOURCE_DIR}/perf/cluster_pairs.cpp ${PROJECT_SOURCE_DIR}/perf/workload.cpp
  THREADS 1 2)
# One thread: 108 particles are too few to share; on the loaded 2-core machine
# two threads spun at the barriers of the 1e5 small steps for 67 s of CPU, against 1.4 s.
molten_add_test(test_nve_drift SOURCES test_nve_drift.cpp THREADS 1)

# Robustness (docs/robustness.md): resource limits, and the program under kills and full disks.
molten_add_test(test_robustness SOURCES test_robustness.cpp)
add_test(NAME fault_injection
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_injection.sh $<TARGET_FILE:molten> ${PROJECT_SOURCE_DIR}/scenes)
set_tests_properties(fault_injection PROPERTIES TIMEOUT 300)
# A run far past its stable time step (docs/tradeoff.md, "Stability at the extremes").
add_test(NAME blowup COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/blowup_test.sh $<TARGET_FILE:molten>)
add_subdirectory(fuzz)
# Planted bugs the sanitizer builds must report (scripts/sanitize.sh); not tests.
add_subdirectory(sanitizer_canary)
