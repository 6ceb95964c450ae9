# The kernels are compiled into molten_core (core/CMakeLists.txt defines it):
# the simulation calls them and they read the core's store and lists.
target_sources(molten_core PRIVATE
  dispatch.cpp
  pair_model.cpp
  parallel/pair_kernel.cpp
  reference/brute_force_neighbours.cpp
  reference/pair_kernel.cpp)

# The parallel kernels' dispatch table in slices by (force, heat, damping,
# validity), one translation unit each so they compile in parallel. Each slice
# is five fields: name, force, heat, damping, validity.
set(slices heat false true false error)
foreach(v IN ITEMS error clamp gas)
  list(APPEND slices force_heat_${v} true true false ${v}  force_heat_damping_${v} true true true ${v}
                     force_${v} true false false ${v}      force_damping_${v} true false true ${v})
endforeach()
list(LENGTH slices count)
set(index 0)
while(index LESS count)
  list(SUBLIST slices ${index} 5 row)
  list(GET row 0 SLICE)
  list(GET row 1 FORCE)
  list(GET row 2 HEAT)
  list(GET row 3 DAMPING)
  list(GET row 4 VALIDITY)
  configure_file(parallel/kernel_table_slice.cpp.in
                 ${CMAKE_CURRENT_BINARY_DIR}/parallel/kernel_table_${SLICE}.cpp @ONLY)
  target_sources(molten_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/parallel/kernel_table_${SLICE}.cpp)
  math(EXPR index "${index} + 5")
endwhile()
