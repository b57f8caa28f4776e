#!/usr/bin/env bash
# kill -9 at random moments must never alter what a run produces: after runs of a graph killed at
# seeded random times on one cache, a run to the end gives outputs byte-identical to a run that
# was never interrupted, and `pipe cache verify` finds every entry intact (KILLS runs a graph). Two graphs:
# the FEM clamped block (TetGen and the Newton solver) and the hoi example (simulated
# demonstrations through force types to hoi units).
#   tests/kill_and_resume.sh PIPE SOURCE_DIR [KILLS per graph]
set -euo pipefail
pipe=$1
source=$2
kills=${3:-25}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# Byte for byte, except that a Path value names a file of its own run directory.
same_outputs() {
  local a=$1 b=$2 bad=0
  while IFS= read -r -d '' file; do
    local rel=${file#"$a"/}
    if [ ! -f "$b/$rel" ]; then echo "missing after the kills: $rel"; bad=1; continue; fi
    cmp -s "$file" "$b/$rel" && continue
    if [[ $rel == *.json ]] && diff -q <(sed "s#$a#RUN#g" "$file") <(sed "s#$b#RUN#g" "$b/$rel") > /dev/null; then continue; fi
    echo "differs after the kills: $rel"; bad=1
  done < <(find "$a/outputs" -type f -print0)
  return $bad
}

# Groups of five runs killed at random moments on one cache, each group then run to the end and
# compared; the cache is cleared between groups, so every group starts from nothing and its kills
# fall while entries are being written.
resume() {
  local graph=$1 name=$2
  local start end
  # The first command of a fresh build scans the plugins into the registry cache: not timed.
  "$pipe" validate "$graph" > /dev/null
  # Nor is the first run: it pages the plugins' libraries in, which a fresh build's first run
  # pays for once, and kill times drawn from it would fall after most runs had finished.
  "$pipe" run "$graph" --no-cache --out "$work/$name-warm-up" -q > /dev/null
  start=$(date +%s.%N)
  "$pipe" run "$graph" --no-cache --out "$work/$name-reference" -q > /dev/null
  end=$(date +%s.%N)
  # Kill times drawn over the first 70 % of an uninterrupted run, from one seeded stream.
  local delays
  mapfile -t delays < <(awk -v n="$kills" -v a="$start" -v b="$end" \
    'BEGIN { srand(17); for (i = 0; i < n; i++) printf "%.3f\n", 0.02 + 0.7 * rand() * (b - a) }')
  # A run that finishes before its kill says the machine now runs faster than when the reference
  # was timed (other tests were sharing the cores then): later kill times shrink by a quarter.
  local completed=0 killed=0 k=0 scale=1
  for group in $(seq 1 $((kills / 5))); do
    for i in 1 2 3 4 5; do
      local delay
      delay=$(awk -v d="${delays[k]}" -v s="$scale" 'BEGIN { printf "%.3f", d * s }')
      if (timeout -s KILL "$delay" "$pipe" run "$graph" --cache-dir "$work/$name-cache" --out "$work/$name-$group-$i" -q) \
        > /dev/null 2>&1; then
        completed=$((completed + 1))
        scale=$(awk -v s="$scale" 'BEGIN { printf "%.4f", s * 0.75 }')
        # A finished run leaves a warm cache, on which the next runs would finish before their
        # kill: start the group's cache over, so every kill falls while entries are written.
        "$pipe" cache --cache-dir "$work/$name-cache" clear > /dev/null
      else
        killed=$((killed + 1))
      fi
      k=$((k + 1))
    done 2> /dev/null  # bash's own "Killed" notices
    "$pipe" run "$graph" --cache-dir "$work/$name-cache" --out "$work/$name-$group-final" -q > /dev/null
    "$pipe" cache --cache-dir "$work/$name-cache" verify > "$work/verify.txt" || { cat "$work/verify.txt"; exit 1; }
    same_outputs "$work/$name-reference" "$work/$name-$group-final"
    "$pipe" cache --cache-dir "$work/$name-cache" clear > /dev/null
  done
  echo "$name: $killed runs killed at seeded random moments ($completed finished first); each group's next run matched an uninterrupted one, and the cache verified"
  [ "$killed" -ge $((kills / 3)) ] || { echo "$name: too few runs were killed for the test to mean anything"; exit 1; }
}

resume "$source/pipelines/examples/fem-clamped-block.yaml" fem
resume "$source/pipelines/examples/hoi.yaml" hoi
