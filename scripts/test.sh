#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build everything, run the tests.
# Usage: bash scripts/test.sh [release|portable]
#   release   (default) optimised for this machine (-march=native), in build/release
#   portable  the same suite built without -march=native, in build/portable: the
#             code a machine without AVX-512 or AVX compiles (the four-lane kernel
#             rows, the list's portable scan, the portable min / max); no benchmarks
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-release}
case $preset in
  release|portable) ;;
  *) echo "test.sh: unknown preset '$preset' (release or portable)" >&2; exit 2 ;;
esac
bash scripts/install-deps.sh
cmake --preset "$preset"
cmake --build "build/$preset"
ctest --preset "$preset" -j "$(nproc)"
