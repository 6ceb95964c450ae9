# Continuum checks and structure analysis (FFTW); sources are added to molten_core.
target_sources(molten_core PRIVATE
  bonds.cpp
  continuum_check.cpp
  heat_noise.cpp
  grid.cpp
  nve_drift.cpp
  spectral_heat.cpp
  structure_factor.cpp)
target_link_libraries(molten_core PUBLIC PkgConfig::FFTW3)

# The convergence study behind docs/continuum-checks.md.
add_executable(molten_heat_study heat_study.cpp)
target_link_libraries(molten_heat_study PRIVATE molten::core molten::flags)

# The heat-sum noise table of docs/model.md.
add_executable(molten_heat_noise heat_noise_study.cpp)
target_link_libraries(molten_heat_noise PRIVATE molten::core molten::flags)

# The long-run NVE drift of docs/tradeoff.md ("Stability at the extremes").
add_executable(molten_nve_drift nve_drift_study.cpp)
target_link_libraries(molten_nve_drift PRIVATE molten::core molten::flags)

# The data behind docs/model.md's figures (docs/figures/make_figures.py plots them).
add_executable(molten_figure_data figure_data.cpp)
target_link_libraries(molten_figure_data PRIVATE molten::core molten::flags)
