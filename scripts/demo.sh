#!/usr/bin/env bash
# Sets up, builds and runs the main pipeline.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"$(nproc)"
build/bin/pipe run pipelines/mirroring.yaml "$@"
