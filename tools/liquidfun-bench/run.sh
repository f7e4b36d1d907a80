#!/usr/bin/env bash
# The liquidfun tank with fluid_tank's arguments, pinned to one core as liquidfun's reference
# timings were (tests/data/liquidfun/README.md):
#   tools/liquidfun-bench/run.sh --side 20 --groups 2 --warmup 200 --steps 1000
# prints fluid_tank's RESULT line (median ms per step over the timed steps). LF_NAME picks a
# comparison build of build.sh.
set -euo pipefail
bin="$(cd "$(dirname "$0")/../.." && pwd)/target/liquidfun-bench${LF_NAME:+-$LF_NAME}/lfbench"
side=20 groups=2 warmup=200 steps=2000
while [ $# -gt 0 ]; do
  case "$1" in
    --side) side=$2; shift ;;
    --groups) groups=$2; shift ;;
    --warmup) warmup=$2; shift ;;
    --steps) steps=$2; shift ;;
    --threads) shift ;; # liquidfun is single-threaded
    *) echo "unknown argument $1" >&2; exit 2 ;;
  esac
  shift
done
exec taskset -c 0 "$bin" tank "$side" "$groups" "$warmup" "$steps"
