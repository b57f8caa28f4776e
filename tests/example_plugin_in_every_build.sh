#!/usr/bin/env bash
# The README's first graph file, pipelines/hello.yaml, uses the example plugin: a build
# configured as scripts/demo.sh configures it (no tests, no benchmarks, only some plugins) must
# still build that plugin, and must not install it.
set -euo pipefail
source=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake -S "$source" -B "$work/build" -DPIPE_BUILD_TESTS=OFF -DPIPE_BUILD_BENCH=OFF -DPIPE_PLUGINS=glove \
      > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" --target help > "$work/targets.txt"
grep -qx '\.\.\. pipe_plugin_example' "$work/targets.txt" \
  || { echo "a build without tests has no pipe_plugin_example target"; exit 1; }
if grep -q 'pipe-example' "$work/build/docs/example-plugin/cmake_install.cmake" 2>/dev/null; then
  echo "the example plugin would be installed"; exit 1
fi
echo "the example plugin is built without the tests and not installed"
