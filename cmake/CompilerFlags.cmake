# Compiler flags shared by every molten target, collected on one interface target.
add_library(molten_flags INTERFACE)
add_library(molten::flags ALIAS molten_flags)

target_compile_options(molten_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # ISO mode turns contraction off; FMA is allowed explicitly. Results stay
  # independent of the thread count because every particle's sums keep one order.
  -ffp-contract=fast
  # sqrt() setting errno keeps GCC from vectorising the pair loop; results are
  # unchanged (IEEE sqrt is exact) and nothing in molten reads errno.
  -fno-math-errno
  # Without it GCC 12 does not vectorise the double-to-float conversions of the
  # mixed-precision pair loop (a conversion may raise an FP exception). Nothing
  # in molten reads or traps FP exception flags; it permits no reassociation,
  # so sums keep their order and results stay thread-count independent.
  -fno-trapping-math
  # GCC 12 reports std::string concatenation as overlapping memcpy (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  # Without AVX (MOLTEN_NATIVE=OFF) GCC notes that passing a 256- or 512-bit
  # vector changes the calling convention between code compiled with and
  # without AVX. Every molten unit is compiled with these same flags, and the
  # functions that take or return simd vectors are inline or file-local, so
  # no call crosses such a boundary.
  $<$<CXX_COMPILER_ID:GNU>:-Wno-psabi>)

if(MOLTEN_NATIVE)
  target_compile_options(molten_flags INTERFACE -march=native)
endif()

if(MOLTEN_SANITIZE)
  target_compile_options(molten_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(molten_flags INTERFACE -fsanitize=address,undefined)
endif()

# ThreadSanitizer: the `tsan` preset (clang with LLVM's libomp). GCC's libgomp
# is not instrumented, so its barriers look like races; libomp run with the
# Archer tool (OMP_TOOL_LIBRARIES=libarcher.so, scripts/sanitize.sh) tells
# TSan about every OpenMP synchronisation instead, and needs no suppressions.
option(MOLTEN_TSAN "Build with ThreadSanitizer (clang and libomp; see scripts/sanitize.sh)" OFF)
if(MOLTEN_TSAN)
  if(MOLTEN_SANITIZE)
    message(FATAL_ERROR "MOLTEN_TSAN and MOLTEN_SANITIZE (AddressSanitizer) cannot be combined")
  endif()
  target_compile_options(molten_flags INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(molten_flags INTERFACE -fsanitize=thread)
endif()

# libFuzzer targets (tests/fuzz, scripts/fuzz.sh): clang only. The library
# code is built with fuzzer coverage and ASan+UBSan; each target adds the
# fuzzer's main() at link time.
option(MOLTEN_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)
if(MOLTEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MOLTEN_FUZZ needs clang (e.g. -DCMAKE_CXX_COMPILER=clang++-14); found ${CMAKE_CXX_COMPILER_ID}")
  endif()
  target_compile_options(molten_flags INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(molten_flags INTERFACE -fsanitize=address,undefined)
endif()
