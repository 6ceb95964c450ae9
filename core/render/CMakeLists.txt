# The engine's own PNG renderer; sources are added to molten_core.
target_sources(molten_core PRIVATE camera.cpp png_writer.cpp renderer.cpp)
