#!/bin/bash
# Side-by-side timing of `ahqp hlsp bench` (this build, optionally a second solver library) and
# LexLS on the same sequences, interleaved run by run so that the machine's load affects all of
# them alike (docs/benchmarks.md, "Run of 2026-12-22, second round").
#
#   bench/solver/side_by_side.sh AHQP_BINARY ROUNDS [BASE_LIBRARY_DIR] [LEXLS_DRIVER]
#
# AHQP_BINARY     build/ahqp
# ROUNDS          how many times every sequence is run by every program
# BASE_LIBRARY_DIR a folder holding another libahqp_solver.so (e.g. main's), loaded into the same
#                 binary with LD_LIBRARY_PATH (the binary's RUNPATH gives way to it); "" for none
# LEXLS_DRIVER    a LexLS driver that reads the plain-text form of a sequence (FILE.txt next to
#                 it, as written by its convert.py) and prints `ahqp hlsp bench`'s JSON line; ""
#                 for none. LexLS is not part of this repository.
#
# One line per run: UTC time, 1-minute load average, program, sequence, and its JSON.
# For tails that are the solvers' and not the other jobs' time slices, run it (as root) under
# `chrt -f 50 taskset -c 1` (docs/benchmarks.md, "Run of 2026-12-22, third round").
set -euo pipefail
ahqp=$1
rounds=$2
base=${3:-}
lexls=${4:-}
here=$(cd "$(dirname "$0")" && pwd)
sequences=$(cd "$here/../.." && pwd)/../shared/hlsp-problems/sequences
repeat_of() {
  case $1 in
    scaling-n120) echo 10 ;;
    scaling-n60) echo 5 ;;
    panda-reach | humanoid-crouch-reach) echo 1 ;;
    *) echo 3 ;;
  esac
}
file_of() {
  if [ "$1" = humanoid-crouch-reach ]; then echo "$here/humanoid/$1.json"; else echo "$sequences/$1.json"; fi
}
stamp() { echo "$(date -u +%H:%M:%S) load $(cut -d' ' -f1 /proc/loadavg)"; }
for round in $(seq "$rounds"); do
  for seq in scaling-n13 scaling-n30 scaling-n60 scaling-n120 panda-reach humanoid-crouch-reach; do
    r=$(repeat_of "$seq")
    f=$(file_of "$seq")
    if [ -n "$base" ]; then
      echo "$(stamp) base  $seq $(LD_LIBRARY_PATH=$base "$ahqp" hlsp bench "$f" --repeat "$r")"
    fi
    echo "$(stamp) ahqp  $seq $("$ahqp" hlsp bench "$f" --repeat "$r")"
    if [ -n "$lexls" ]; then
      txt="$(dirname "$lexls")/$seq.txt"
      if [ -f "$txt" ]; then echo "$(stamp) lexls $seq $("$lexls" "$txt" "$r" 2>/dev/null | tail -1)"; fi
    fi
  done
done
