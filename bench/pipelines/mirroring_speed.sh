#!/usr/bin/env bash
# Speed of `pipe run pipelines/mirroring.yaml` (the targets: under 2 minutes cold on 2 cores,
# under 5 seconds when nothing changed, and a change to the executor's parameters reruns only
# the stages after it). Uses a private cache and run directory, so it measures a true cold run
# and leaves the user's .pipe/cache alone.
#
#   bench/pipelines/mirroring_speed.sh [path/to/pipe]
set -euo pipefail
cd "$(dirname "$0")/../.."
pipe=${1:-build/bin/pipe}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

run() {  # label, extra args...
  local label=$1
  shift
  local start end
  start=$(date +%s.%N)
  "$pipe" run pipelines/mirroring.yaml --cache-dir "$work/cache" --out "$work/run-$label" "$@" > "$work/$label.log" 2>&1
  end=$(date +%s.%N)
  local ran cached
  ran=$(grep -cE '^[a-z_0-9]+ +ran ' "$work/$label.log" || true)
  cached=$(grep -cE '^[a-z_0-9]+ +cached ' "$work/$label.log" || true)
  printf '%-28s %7.1f s   %2d stages ran, %2d cached\n' "$label" "$(awk -v a="$start" -v b="$end" 'BEGIN{print b-a}')" "$ran" "$cached"
  if [ "$label" = "executor-parameter-changed" ]; then
    echo "  stages that ran: $(grep -E '^[a-z_0-9]+ +ran ' "$work/$label.log" | awk '{print $1}' | tr '\n' ' ')"
  fi
}

echo "pipe run pipelines/mirroring.yaml on $(nproc) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs))"
echo "BLAS: $(readlink -f /etc/alternatives/libblas.so.3-x86_64-linux-gnu 2>/dev/null || echo unknown)"
run cold
run unchanged
run executor-parameter-changed --set mirror_bottle1.trials=27
