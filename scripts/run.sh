#!/usr/bin/env bash
# Quick start, command 1: install what is missing, build, and run the main job:
# the built-in beam_melt scene (scenes/beam_melt.toml). Extra arguments go to
# `molten run` (try --help), e.g. `bash scripts/run.sh scenes/heat_bar.toml`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build build/release --target molten
exec build/release/core/molten run "$@"
