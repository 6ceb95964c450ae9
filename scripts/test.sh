#!/usr/bin/env bash
# Quick start, command 2: install what is missing, build everything, run the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release
cmake --build build/release
ctest --preset release -j "$(nproc)"
