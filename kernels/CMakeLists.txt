# The kernels are compiled into molten_core (core/CMakeLists.txt defines it):
# the simulation calls them and they read the core's store and lists.
target_sources(molten_core PRIVATE
  dispatch.cpp
  pair_model.cpp
  parallel/kernel_table_force.cpp
  parallel/kernel_table_force_damping.cpp
  parallel/kernel_table_force_heat.cpp
  parallel/kernel_table_force_heat_damping.cpp
  parallel/kernel_table_heat.cpp
  parallel/pair_kernel.cpp
  reference/brute_force_neighbours.cpp
  reference/pair_kernel.cpp)
