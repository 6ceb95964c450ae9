# The kernels are compiled into molten_core (core/CMakeLists.txt defines it):
# the simulation calls them and they read the core's store and lists.
target_sources(molten_core PRIVATE
  dispatch.cpp
  pair_model.cpp
  parallel/pair_kernel.cpp
  reference/brute_force_neighbours.cpp
  reference/pair_kernel.cpp)

# The parallel kernels' dispatch table in slices by (force, heat, damping).
foreach(slice IN ITEMS "force_heat;true;true;false" "force_heat_damping;true;true;true"
                       "force;true;false;false" "force_damping;true;false;true" "heat;false;true;false")
  list(GET slice 0 SLICE)
  list(GET slice 1 FORCE)
  list(GET slice 2 HEAT)
  list(GET slice 3 DAMPING)
  configure_file(parallel/kernel_table_slice.cpp.in
                 ${CMAKE_CURRENT_BINARY_DIR}/parallel/kernel_table_${SLICE}.cpp @ONLY)
  target_sources(molten_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/parallel/kernel_table_${SLICE}.cpp)
endforeach()
