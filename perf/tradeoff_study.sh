#!/usr/bin/env bash
# The speed-accuracy study of docs/tradeoff.md: builds molten_tradeoff, runs it
# (about 40 minutes on 2 quiet cores; --quick: a few minutes, to check it runs),
# and writes docs/figures/tradeoff.csv and tradeoff.png and prints the table.
# Usage: bash perf/tradeoff_study.sh [--quick]   (build folder: BUILD_DIR, default build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build/release}
bash scripts/install-deps.sh python3-matplotlib
[ -f "$build/CMakeCache.txt" ] || cmake --preset release -B "$build"
cmake --build "$build" -j "$(nproc)" --target molten_tradeoff
csv=docs/figures/tradeoff.csv
png=docs/figures/tradeoff.png
if [ "${1:-}" = --quick ]; then
  csv=$build/tradeoff-quick.csv
  png=$build/tradeoff-quick.png
fi
"$build/perf/molten_tradeoff" scenes ${1:-} > "$csv.partial"
mv "$csv.partial" "$csv"
/usr/bin/python3 perf/plot_tradeoff.py "$csv" "$png"
echo "tradeoff: $csv, $png" >&2
