#!/usr/bin/env bash
# The bounded fuzz run of the test suite: builds the fuzz targets with clang (in BUILD_DIR,
# apart from the main build) and runs each for a share of TOTAL_SECONDS. Exit 77 = skipped.
set -euo pipefail
root="$1"; build="$2"; total="${3:-45}"
code=0; bash "$root/fuzz/build.sh" "$build" || code=$?
[[ $code -eq 0 ]] || exit $code
targets=("$root"/fuzz/corpus/*/)
share=$(( total / ${#targets[@]} ))
exec bash "$root/fuzz/run.sh" "$share" "$build"
