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
if [ "${1:-}" = "--list" ]; then
  echo "$targets"
  exit 0
fi
if [ $# -ne 2 ] || ! echo "$targets" | grep -qx "$1" || ! [[ $2 =~ ^[0-9]+$ ]]; then
  echo "usage: scripts/fuzz.sh TARGET SECONDS   (targets: $(echo $targets))" >&2
  exit 2
fi
target=$1 seconds=$2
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
