target_sources(molten_core PRIVATE
  diagnostics.cpp
  presets.cpp
  scene_builder.cpp
  scene_reader.cpp
  toml_reader.cpp)
