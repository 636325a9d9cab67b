#!/usr/bin/env bash
# Times two commands in turn, A B A B ..., and prints each pair's wall-time ratio A/B with the median,
# the lowest and the highest ratio: pairing keeps a before/after figure meaningful while the machine's
# speed drifts (docs/performance.md quotes the median and the range).  One warm-up run of each first,
# not counted.  Each command is one string run by `sh -c`; its output is discarded.
#
#   bash scripts/time_alternating.sh RUNS 'NEW_COMMAND' 'OLD_COMMAND'
set -euo pipefail
if [ $# -ne 3 ] || ! [[ "$1" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: $0 RUNS 'COMMAND_A' 'COMMAND_B'   (prints the wall-time ratios A/B)" >&2
  exit 2
fi
runs=$1 a=$2 b=$3
seconds() {
  local start end
  start=$(date +%s.%N)
  sh -c "$1" > /dev/null 2>&1 || { echo "failed (exit $?): $1" >&2; exit 1; }
  end=$(date +%s.%N)
  awk -v s="$start" -v e="$end" 'BEGIN {printf "%.6f\n", e - s}'
}
seconds "$a" > /dev/null
seconds "$b" > /dev/null
ratios=()
for ((k = 1; k <= runs; ++k)); do
  ta=$(seconds "$a")
  tb=$(seconds "$b")
  ratio=$(awk -v a="$ta" -v b="$tb" 'BEGIN {printf "%.6f\n", a / b}')
  printf 'pair %d: A %.3f s, B %.3f s, A/B %.4f\n' "$k" "$ta" "$tb" "$ratio"
  ratios+=("$ratio")
done
printf '%s\n' "${ratios[@]}" | sort -g | awk '{r[NR] = $1} END {
  m = NR % 2 ? r[(NR + 1) / 2] : 0.5 * (r[NR / 2] + r[NR / 2 + 1]);
  printf "A/B wall: median %.4f (%.4f-%.4f) over %d pairs\n", m, r[1], r[NR], NR }'
