#!/usr/bin/env bash
# Whole-process start-up of `pipe` (issue 20, item 1): `exec example.scale` on a 4x3 matrix,
# `describe cluster.kmeans`, `validate pipelines/mirroring.yaml`, `validate
# pipelines/compatibility.yaml` (its stages include the nn plugin's, which links libtorch) and
# `run pipelines/hello.yaml` (uncached). Each command runs RUNS times per binary, interleaved (A B A B ...) so that a change
# of load hits both alike; prints the medians of wall time and of CPU time (user + sys).
#
#   bench/startup/startup_speed.sh AFTER_PIPE [BEFORE_PIPE]   (RUNS=7 by default)
#
# The registry cache lives in a private XDG_CACHE_HOME. Before the timed runs, each binary runs
# each command once with that cache emptied: "cold" is that time (for a binary with a registry
# cache, a scan of every plugin); it also warms the page cache.
set -euo pipefail

after=$(realpath "$1")
before=${2:+$(realpath "$2")}
runs=${RUNS:-7}
repo=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_CACHE_HOME=$work/xdg
# The graphs' $data paths resolve as from the checkout (../shared/data beside it), not from $work.
export PIPE_DATA=${PIPE_DATA:-$(realpath -m "$repo/../shared/data")}
cd "$work"

"$after" exec example.random_matrix -p rows=4 -p cols=3 --seed 1 -o matrix=m.npy -q 2>/dev/null

commands=(
  "exec example.scale -i x=m.npy -p factor=2 -o y=y.npy -q"
  "describe cluster.kmeans"
  "validate $repo/pipelines/mirroring.yaml"
  "validate $repo/pipelines/compatibility.yaml"
  "run $repo/pipelines/hello.yaml --no-cache -q --out run"
)

# Prints "wall cpu" in seconds for one run of `binary args...`: the wall clock around the child
# and its user + system time (getrusage), both to the microsecond (/usr/bin/time rounds to 10 ms).
timed() {
  rm -rf run
  python3 - "$@" <<'PY' || { echo "failed: $*" >&2; exit 1; }
import resource, subprocess, sys, time
cpu = lambda: (lambda u: u.ru_utime + u.ru_stime)(resource.getrusage(resource.RUSAGE_CHILDREN))
cpu_before = cpu()  # python's own start may have waited for children
start = time.perf_counter()
subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
wall = time.perf_counter() - start
print(f"{wall:.4f} {cpu() - cpu_before:.4f}")
PY
}

median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }

echo "load before: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores; runs $runs"
printf "%-62s %-7s %8s %8s %8s\n" command binary cold wall cpu
for cmd in "${commands[@]}"; do
  read -r -a args <<<"$cmd"
  labels=(after)
  binaries=("$after")
  if [ -n "$before" ]; then labels=(before after); binaries=("$before" "$after"); fi
  declare -A first=() walls=() cpus=()
  for i in "${!binaries[@]}"; do
    rm -rf "$XDG_CACHE_HOME"
    first[$i]=$(timed "${binaries[$i]}" "${args[@]}" | cut -d' ' -f1)
  done
  for ((r = 0; r < runs; r++)); do
    for i in "${!binaries[@]}"; do
      read -r wall cpu < <(timed "${binaries[$i]}" "${args[@]}")
      walls[$i]+="$wall "
      cpus[$i]+="$cpu "
    done
  done
  for i in "${!binaries[@]}"; do
    printf "%-62s %-7s %8s %8s %8s\n" "${cmd:0:62}" "${labels[$i]}" "${first[$i]}" \
      "$(tr ' ' '\n' <<<"${walls[$i]}" | grep . | median)" "$(tr ' ' '\n' <<<"${cpus[$i]}" | grep . | median)"
  done
  unset first walls cpus
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
