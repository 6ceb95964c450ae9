file(READ ${PROJECT_SOURCE_DIR}/scenes/beam_melt.toml BEAM_MELT_TOML)
configure_file(builtin_scenes.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/beam_melt.toml)

add_library(molten_core STATIC
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp
  block_claims.cpp
  box.cpp
  cell_grid.cpp
  heat_sources.cpp
  info.cpp
  integrator.cpp
  lattice.cpp
  memory_estimate.cpp
  neighbour_list.cpp
  objects.cpp
  particle_store.cpp
  runner.cpp
  schedule.cpp
  simulation.cpp
  stability.cpp
  validate.cpp)
add_library(molten::core ALIAS molten_core)
target_include_directories(molten_core PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(molten_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX fmt::fmt
  PUBLIC tomlplusplus::tomlplusplus
  PRIVATE molten::flags PNG::PNG)

add_subdirectory(io)
add_subdirectory(scene)
add_subdirectory(analysis)
add_subdirectory(render)

add_executable(molten main.cpp)
target_link_libraries(molten PRIVATE molten::core CLI11::CLI11 molten::flags)
