#!/usr/bin/env bash
# Benchmark (issue #24): the intersection stage (timings.intersections_s: every pair of patches
# crossed, the derived curves fitted, the patches cut) against TetGen's own time on the same model,
# one `sbrm mesh` per model, several runs each, the median of each figure. Target: at most half of
# TetGen's time. Usage: intersections.sh BUILD_DIR [RUNS] (default 3). The load beside.
set -euo pipefail
build=${1:-build}
runs=${2:-3}
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for model in paper/model paper/model_auto examples/twisted_fault_auto examples/crossing_pair_auto; do
  load=$(cut -d' ' -f1-3 /proc/loadavg)
  for r in $(seq "$runs"); do
    "$build/apps/sbrm" mesh "$here/data/$model.yaml" -o "$work/out_$r" > /dev/null 2>&1
    cp "$work/out_$r/report.json" "$work/report_$r.json"
  done
  /usr/bin/python3 - "$model" "$load" "$work"/report_*.json <<'PY'
import json, statistics, sys
reps = [json.load(open(f)) for f in sys.argv[3:]]
x = statistics.median(r["timings"]["intersections_s"] for r in reps)
t = statistics.median(r["timings"]["tetgen_s"] for r in reps)
n = len(reps[0].get("intersections", []))
print(f"{sys.argv[1]}: {n} derived curves; intersections {x:.4f} s, TetGen {t:.3f} s: {x / t:.1%} of TetGen "
      f"({'within' if x <= 0.5 * t else 'ABOVE'} the target of 50%); median of {len(reps)} runs, load before {sys.argv[2]}")
PY
  rm -f "$work"/report_*.json
done
