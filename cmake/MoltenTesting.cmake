include(GoogleTest)

# molten_add_test(NAME SOURCES... [THREADS n1 n2 ...])
# Builds one GoogleTest executable. Without THREADS it is registered once; with
# THREADS every test in it is registered once per thread count, with
# OMP_NUM_THREADS set, so each OpenMP path runs at 1, 2, 3 and 4 threads.
function(molten_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;THREADS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE molten::core GTest::gtest_main molten::flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(NOT ARG_THREADS)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
    return()
  endif()
  foreach(nt IN LISTS ARG_THREADS)
    gtest_discover_tests(${name}
      TEST_SUFFIX ".omp${nt}"
      PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=${nt}"
      DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()
