#!/usr/bin/env bash
# Sets up, builds and runs every test: the whole suite in build/, then the core's tests again
# under AddressSanitizer and UndefinedBehaviorSanitizer in build-asan/, then every reader's fuzz
# target for a few seconds in build-fuzz/ (clang, libFuzzer; fuzz/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
scripts/setup.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPIPE_BUILD_TESTS=ON -DPIPE_BUILD_BENCH=ON -DPIPE_PLUGINS=
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DPIPE_SANITIZE=ON -DPIPE_BUILD_PLUGINS=OFF -DPIPE_BUILD_BENCH=OFF
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1 ctest --test-dir build-asan --output-on-failure -j"$jobs" -E out_of_tree_plugin
cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPIPE_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++
cmake --build build-fuzz -j"$jobs"
ctest --test-dir build-fuzz --output-on-failure -j"$jobs"
