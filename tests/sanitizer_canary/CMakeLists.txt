# Programs with a planted bug that the sanitizer builds must report
# (scripts/sanitize.sh fails if one runs clean). Only in the sanitizer presets
# and never registered with ctest: they fail by design.
if(MOLTEN_TSAN)
  add_executable(race_canary race_canary.cpp)
  target_link_libraries(race_canary PRIVATE OpenMP::OpenMP_CXX molten::flags)
endif()
if(MOLTEN_SANITIZE)
  add_executable(heap_overflow_canary heap_overflow_canary.cpp)
  target_link_libraries(heap_overflow_canary PRIVATE molten::flags)
endif()
