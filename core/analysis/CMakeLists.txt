# Continuum checks and structure analysis (FFTW); sources are added to molten_core.
target_sources(molten_core PRIVATE
  bonds.cpp
  continuum_check.cpp
  grid.cpp
  spectral_heat.cpp
  structure_factor.cpp)
target_link_libraries(molten_core PUBLIC PkgConfig::FFTW3)

# The convergence study behind docs/continuum-checks.md.
add_executable(molten_heat_study heat_study.cpp)
target_link_libraries(molten_heat_study PRIVATE molten::core molten::flags)
