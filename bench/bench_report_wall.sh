#!/usr/bin/env bash
# A default `flexure report`, wall and CPU of all its processes, alternating source trees
# (issue 13).
#
# Run: bash bench/bench_report_wall.sh N TREE [TREE...] [-- REPORT-OPTIONS]
#   e.g. git archive OLD | tar -x -C /tmp/old; bash bench/bench_report_wall.sh 4 /tmp/old .
# Each run is `python -m flexure report -q --out DIR` with PYTHONPATH=TREE, from a scratch
# folder (outside the trees); /usr/bin/time counts the joined child processes (the fillet
# check's worker, the second picture process).  Prints: tree, wall s, user s, system s,
# the 1-minute load average.  Each tree runs once first, not counted: Numba compiles into
# its cache, and Python writes the bytecode of the tree's modules, as `pip install .`
# does for an installed copy (PYTHONDONTWRITEBYTECODE, set in some sandboxes, is unset
# here: without those caches every run compiles flexure's ~150 modules, 0.15-0.2 s).
set -euo pipefail
unset PYTHONDONTWRITEBYTECODE
n=$1; shift
trees=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do trees+=("$(cd "$1" && pwd)"); shift; done
[ "${1:-}" = "--" ] && shift
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cd "$scratch"
export MPLBACKEND=Agg
for tree in "${trees[@]}"; do
  PYTHONPATH=$tree python -m flexure report -q "$@" --out out > /dev/null
done
for _ in $(seq "$n"); do
  for tree in "${trees[@]}"; do
    rm -rf out
    t=$( { PYTHONPATH=$tree /usr/bin/time -f "%e %U %S" python -m flexure report -q "$@" \
           --out out > /dev/null; } 2>&1 | tail -1)
    echo "$tree $t $(cut -d' ' -f1 /proc/loadavg)"
  done
done
