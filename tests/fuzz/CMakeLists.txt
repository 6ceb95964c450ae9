# Fuzz targets (docs/robustness.md). Every target is built twice over:
# - fuzz_replay_<t> in every build: runs the corpus and the regressions (inputs
#   that once crashed) once each, as the ctest test fuzz_replay_<t>;
# - fuzz_<t> with MOLTEN_FUZZ=ON (clang): the libFuzzer binary scripts/fuzz.sh runs.
set(MOLTEN_FUZZ_TARGETS scene checkpoint lammps_data xyz)
foreach(t IN LISTS MOLTEN_FUZZ_TARGETS)
  add_executable(fuzz_replay_${t} fuzz_${t}.cpp replay.cpp)
  target_link_libraries(fuzz_replay_${t} PRIVATE molten::core molten::flags)
  add_test(NAME fuzz_replay_${t}
    COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
  if(MOLTEN_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE molten::core molten::flags)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
