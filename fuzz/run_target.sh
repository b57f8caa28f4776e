#!/usr/bin/env bash
# Runs one built fuzz target for SECONDS: new inputs go to corpus/NAME beside the binary, the
# committed seeds (fuzz/seeds/NAME) and any further seed directories are read. A crash, a
# sanitizer report, an escaping exception or an input running over 10 s fails the run; the
# input is saved as artifacts/NAME-crash-... (or -timeout-, -oom-) beside the binary.
#   fuzz/run_target.sh BINARY SECONDS [SEED_DIR...]
set -euo pipefail
binary=$1 seconds=$2
shift 2
name=$(basename "$binary")
name=${name#fuzz_}
here=$(cd "$(dirname "$0")" && pwd)
out=$(cd "$(dirname "$binary")" && pwd)
mkdir -p "$out/corpus/$name" "$out/artifacts"
export LSAN_OPTIONS="suppressions=$here/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# -timeout: one input longer than this is a hang. -rss_limit_mb: ASan's shadow plus the readers
# stays well under it; a reader allocating for a size a header claims does not.
# A fixed seed (PIPE_FUZZ_SEED, default 1) so that a short run in the test suite explores the same
# inputs each time instead of failing at random on a finding another run would not make.
exec "$binary" -seed="${PIPE_FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
  -artifact_prefix="$out/artifacts/$name-" "$out/corpus/$name" "$here/seeds/$name" "$@"
