add_library(molten_core STATIC
  box.cpp
  cell_grid.cpp
  demo.cpp
  integrator.cpp
  lattice.cpp
  neighbour_list.cpp
  particle_store.cpp
  simulation.cpp
  stability.cpp)
add_library(molten::core ALIAS molten_core)
target_include_directories(molten_core PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(molten_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt
  PRIVATE molten::flags tomlplusplus::tomlplusplus PNG::PNG)

add_subdirectory(io)
add_subdirectory(render)

add_executable(molten main.cpp)
target_link_libraries(molten PRIVATE molten::core CLI11::CLI11 molten::flags)
