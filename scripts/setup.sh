#!/usr/bin/env bash
# Installs the Debian 12 packages pipe needs, calling apt-get only for those that are missing,
# so running it again costs a second. The core's lists are below; each plugin lists its own in
# plugins/<name>/packages.txt (one package a line, '#' starts a comment, `test:` marks packages
# only its tests and benchmarks need).
#   scripts/setup.sh                      everything: every plugin, the tests, the benchmarks
#   scripts/setup.sh --build PLUGIN...    only what building and running these plugins needs
#                                         (scripts/demo.sh: a first run installs a third as much)
set -euo pipefail
cd "$(dirname "$0")/.."

core_packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libxxhash-dev libcli11-dev
  # Debian's default BLAS is the slow reference one.
  libopenblas0-pthread
  # The run report draws the pipeline graph with Graphviz.
  libgraphviz-dev
  # The replay pages (pipe/scene_page.h) inline three.js and its OrbitControls from here.
  libjs-three
)
core_test_packages=(
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # The report's test opens the page in headless Chromium.
  chromium
  # The fuzz targets (fuzz/README.md) are built with clang's libFuzzer.
  clang
)

source scripts/packages.sh
wanted=("${core_packages[@]}")
if [ "${1:-}" = "--build" ]; then
  shift
  for plugin in "$@"; do
    list=plugins/$plugin/packages.txt
    [ -d "plugins/$plugin" ] || { echo "setup: no plugin '$plugin' (plugins/$plugin)" >&2; exit 2; }
    [ -f "$list" ] || continue
    mapfile -t -O "${#wanted[@]}" wanted < <(packages_in "$list" build)
  done
elif [ $# -eq 0 ]; then
  wanted+=("${core_test_packages[@]}")
  for list in plugins/*/packages.txt; do
    [ -f "$list" ] || continue
    mapfile -t -O "${#wanted[@]}" wanted < <(packages_in "$list")
  done
else
  echo "usage: scripts/setup.sh [--build PLUGIN...]" >&2
  exit 2
fi
mapfile -t missing < <(missing_packages "${wanted[@]}")

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#wanted[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
