#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in their own build folder (default: build-fuzz).
# Exit 77 (and a message) when clang or libFuzzer is not available.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build-fuzz}"
if ! command -v clang >/dev/null || ! command -v clang++ >/dev/null; then
  echo "SKIP: clang/clang++ not found; the fuzz targets need clang's libFuzzer"
  exit 77
fi
mkdir -p "$build"
probe='extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return 0; }'
if ! echo "$probe" | clang++ -x c++ -fsanitize=fuzzer,address,undefined - -o "$build/libfuzzer-probe" \
    >"$build/libfuzzer-probe.log" 2>&1; then
  echo "SKIP: clang++ cannot link -fsanitize=fuzzer,address,undefined (see $build/libfuzzer-probe.log)"
  exit 77
fi
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DAHQP_FUZZ=ON \
    -DAHQP_BUILD_TESTS=OFF -DAHQP_BUILD_BENCHMARKS=OFF -DAHQP_BUILD_APPS=OFF \
    -DAHQP_BUILD_EXAMPLES=OFF >"$build/configure.log" 2>&1 ||
    { cat "$build/configure.log"; exit 1; }
fi
cmake --build "$build" --target fuzzers -j "${FUZZ_BUILD_JOBS:-2}" >"$build/build.log" 2>&1 ||
  { tail -50 "$build/build.log"; exit 1; }
