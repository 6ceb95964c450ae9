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
  # GCC 12 reports std::string concatenation as overlapping memcpy (GCC bug 105651).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

if(MOLTEN_NATIVE)
  target_compile_options(molten_flags INTERFACE -march=native)
endif()

if(MOLTEN_SANITIZE)
  target_compile_options(molten_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(molten_flags INTERFACE -fsanitize=address,undefined)
endif()
