cmake_minimum_required(VERSION 3.25)
project(molten VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Thermal-particle engine: solids that soften, melt, flow and freeze")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MOLTEN_NATIVE "Compile for the build machine's SIMD width (-march=native)" ON)
option(MOLTEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOLTEN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MOLTEN_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CompilerFlags)
include(Dependencies)

add_subdirectory(core)
add_subdirectory(kernels)

if(MOLTEN_BUILD_TESTS)
  enable_testing()
  include(MoltenTesting)
  add_subdirectory(tests)
endif()
if(MOLTEN_BUILD_BENCHMARKS)
  add_subdirectory(perf)
endif()
