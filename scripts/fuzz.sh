#!/usr/bin/env bash
# Runs one fuzz target for SECONDS (fuzz/README.md): configures build-fuzz/ with clang when it is
# not yet, builds the target, and fuzzes it from its committed seeds plus, when ../shared/data
# exists beside the checkout, the real recordings it reads (read in place, never copied).
#   scripts/fuzz.sh TARGET SECONDS        e.g. scripts/fuzz.sh npy 600
#   scripts/fuzz.sh --list
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-fuzz
targets=$(ls fuzz/targets | sed 's/\.cpp$//')
# The packages a target needs beyond the core's (fuzz/CMakeLists.txt leaves it out without them):
# rosbag compiles the ros plugin's bag readers against Debian's ROS 1.
source scripts/packages.sh
missing_for() {
  [ "$1" = rosbag ] || return 0
  mapfile -t wanted < <(packages_in plugins/ros/packages.txt)
  missing_packages "${wanted[@]}"
}
if [ "${1:-}" = "--list" ]; then
  for t in $targets; do
    missing=$(missing_for "$t" | tr '\n' ' ')
    if [ -n "$missing" ]; then echo "$t   (not buildable here, missing: $missing)"; else echo "$t"; fi
  done
  exit 0
fi
if [ $# -ne 2 ] || ! echo "$targets" | grep -qx "$1" || ! [[ $2 =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS   (targets: $(echo $targets))" >&2
  exit 2
fi
target=$1 seconds=$2
missing=$(missing_for "$target" | tr '\n' ' ')
if [ -n "$missing" ]; then
  echo "fuzz.sh: $target needs packages this machine lacks: $missing(scripts/setup.sh installs them)" >&2
  exit 2
fi
if [ ! -f $build/CMakeCache.txt ]; then
  cmake -S . -B $build -DPIPE_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++
fi
cmake --build $build -j"$(nproc)" --target fuzz_"$target"

shared=../shared/data/openbottle
extra=()
case $target in
  mat_windows) extra=("$shared/human") ;;
  robot_recording | robot_trial_csv) extra=("$shared/robot" "$shared/robot_feb17") ;;
  jaog_grammar | jaog_corpus | pcfg) extra=("$shared/grammar") ;;
esac
seeds=()
for dir in "${extra[@]}"; do
  [ -d "$dir" ] && seeds+=("$dir")
done
exec fuzz/run_target.sh $build/fuzz/fuzz_"$target" "$seconds" "${seeds[@]}"
