#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job.
# Extra arguments go to `molten run` (try --help).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build build/release --target molten
exec build/release/core/molten run "$@"
