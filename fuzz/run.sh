#!/usr/bin/env bash
# Runs every fuzz target for a while (the documented longer run; see docs/reliability.md).
#   fuzz/run.sh [SECONDS_PER_TARGET] [BUILD_DIR]     default: 600 s per target, build-fuzz
# New inputs go to BUILD_DIR/corpus/<target>; the shipped seeds in fuzz/corpus/<target> are only
# read. A crash, a hang (> 10 s on one input), a leak or a sanitizer report stops the target,
# leaves its input in BUILD_DIR/artifacts and makes this script fail.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-600}"
build="${2:-$root/build-fuzz}"
bash "$root/fuzz/build.sh" "$build"
mkdir -p "$build/artifacts"
status=0
for seeds in "$root"/fuzz/corpus/*/; do
  target="$(basename "$seeds")"
  binary="$build/fuzz/fuzz_$target"
  [[ -x "$binary" ]] || { echo "no fuzz target for corpus $target"; status=1; continue; }
  mkdir -p "$build/corpus/$target"
  echo "== fuzz_$target for ${seconds} s"
  if ! "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=16384 \
      -print_final_stats=1 -artifact_prefix="$build/artifacts/$target-" \
      "$build/corpus/$target" "$seeds" 2>"$build/fuzz_$target.log"; then
    echo "FINDING in fuzz_$target:"; tail -40 "$build/fuzz_$target.log"; status=1
  else
    grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$build/fuzz_$target.log" || true
  fi
done
exit $status
