#!/usr/bin/env bash
# Sets up, builds and runs the main pipeline. It installs and builds only what `pipe` and the
# plugins the pipeline uses need (no tests, no benchmarks: scripts/test.sh adds those), so a first
# run is quick.
set -euo pipefail
cd "$(dirname "$0")/.."
graph=pipelines/mirroring.yaml
# A stage's plugin is the part of its `use:` before the first dot.
plugins=$(grep -oE 'use: *[A-Za-z_][A-Za-z0-9_-]*\.' "$graph" | sed -E 's/use: *//; s/\.$//' | sort -u)
scripts/setup.sh --build $plugins
plugins=$(echo $plugins | tr ' ' ';')
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPIPE_BUILD_TESTS=OFF -DPIPE_BUILD_BENCH=OFF \
      "-DPIPE_PLUGINS=$plugins"
cmake --build build -j"$(nproc)"
build/bin/pipe run "$graph" "$@"
