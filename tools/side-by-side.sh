#!/usr/bin/env bash
# Paired timing rounds on a shared machine: each round runs every build once, in turn, with the
# same arguments; prints each build's median ms/step over the rounds, its fastest run, and the
# median over rounds of its ratio to the first build in the same round.
#
#   tools/side-by-side.sh ROUNDS "ARGS" BUILD...
#   tools/side-by-side.sh 10 "--side 20 --groups 2 --warmup 200 --steps 1000 --threads 2" \
#       tools/liquidfun-bench/run.sh target/release/examples/fluid_tank /tmp/fluid_tank_old
#
# A build is any program that takes fluid_tank's arguments and prints its RESULT line. With
# PIN=C every build runs under `taskset -c C` (for one-thread runs: liquidfun's run.sh pins
# itself to core 0, as liquidfun's reference timings were).
set -euo pipefail
rounds=$1
args=$2
shift 2
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for r in $(seq "$rounds"); do
  for b in "$@"; do
    # shellcheck disable=SC2086 # ARGS is a list of arguments
    pin=()
    [ -n "${PIN:-}" ] && pin=(taskset -c "$PIN")
    ms=$("${pin[@]}" "$b" $args 2>/dev/null | sed -n 's/.*ms_per_step=\([0-9.]*\).*/\1/p')
    echo "$r $b $ms" >> "$out"
  done
done
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
first=$1
for b in "$@"; do
  med=$(awk -v b="$b" '$2 == b {print $3}' "$out" | median)
  min=$(awk -v b="$b" '$2 == b {print $3}' "$out" | sort -g | head -1)
  ratio=$(awk -v b="$b" -v f="$first" '$2 == f {base[$1] = $3} $2 == b {mine[$1] = $3}
    END {for (r in mine) print mine[r] / base[r]}' "$out" | median)
  printf '%-50s median %.3f ms  fastest %.3f ms  ratio to first %.3f\n' "$b" "$med" "$min" "$ratio"
done
