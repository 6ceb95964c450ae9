# Every dependency is a Debian package (see scripts/install-deps); nothing is
# vendored or downloaded at build time.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
# FFTW serves the continuum heat solver and S(q) (docs/model.md); found here so
# a machine without it fails at configure time, not halfway through a build.
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)

if(MOLTEN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MOLTEN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
