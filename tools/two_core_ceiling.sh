#!/bin/bash
# What two cores of this machine can give two ranks at most: one process of the whole case (one thread),
# one of half its particles alone, then two of half its particles at once, independent (no MPI between
# them), each pair of runs twice. Two ranks can be no faster than the slower of the two at once.
#
#   usage: tools/two_core_ceiling.sh [OUT_DIR]   (default results/ceiling; Taylor-Green at 1000^2 and 707^2,
#                                                 30 steps: about 10 minutes)
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
OUT=${1:-$ROOT/results/ceiling}
ISPH=$ROOT/build/isph
CASE=$ROOT/cases/verification/taylor_green.toml
mkdir -p "$OUT"
export OMP_NUM_THREADS=1
QUIET=(--set output.snapshot_interval=0 --set output.plots=false --set output.checkpoints=false
       --set numerics.max_steps=30 --threads 1)
loop() {  # the step loop's time of a run, from its summary
  /usr/bin/python3 -c "import json,sys; s=json.load(open(sys.argv[1]+'/summary.json')); \
print(f\"{sys.argv[1]}: particles {s['particles']}, step loop {sum(s['phase_seconds'].values()):.1f} s\")" "$1"
}
run() { "$ISPH" run "$CASE" --out "$1" --set numerics.resolution="$2" "${QUIET[@]}" >/dev/null 2>&1; }
for k in 1 2; do
  run "$OUT/whole_$k" 1000 && loop "$OUT/whole_$k"
  run "$OUT/half_alone_$k" 707 && loop "$OUT/half_alone_$k"
  run "$OUT/half_a_$k" 707 & run "$OUT/half_b_$k" 707
  wait
  loop "$OUT/half_a_$k"
  loop "$OUT/half_b_$k"
done
