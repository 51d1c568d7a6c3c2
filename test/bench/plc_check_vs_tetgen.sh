#!/usr/bin/env bash
# Benchmark: our exact PLC check against TetGen's own intersection detection (`tetgen -d`) on
# the same .poly, in the same run. Usage: plc_check_vs_tetgen.sh BUILD_DIR [LAYERS] [CELLS] [REPEATS]
# Figures: the check's seconds inside `sbrm build` (report.json), the fastest of REPEATS runs of the
# check alone (build/test/bench/sbrm_plc_check_bench, default 5), `tetgen -d`'s own timer, their
# ratios, peak memory (/usr/bin/time -v) and the load average beside them.
set -euo pipefail
build=${1:-build}
layers=${2:-9}
cells=${3:-72}
repeats=${4:-5}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
peak() { awk -F': ' '/Maximum resident set size/ {printf "%.0f MiB", $2 / 1024}' "$1"; }
/usr/bin/python3 "$here/make_layered_model.py" "$work/model.yaml" --layers "$layers" --cells "$cells"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
/usr/bin/time -v "$build/apps/sbrm" build "$work/model.yaml" -o "$work/out" > "$work/build.txt" 2> "$work/build.time"
ours=$(/usr/bin/python3 -c "import json; r = json.load(open('$work/out/report.json')); c = r['plc']['check']; print(r['timings']['plc_check_s'], r['plc']['triangles'], c['ok'], c['pairs_tested'], c.get('pairs_tested_fully', '-'))")
read -r ours_s tris ok pairs full <<< "$ours"
alone=""
if [ -x "$build/test/bench/sbrm_plc_check_bench" ]; then
  /usr/bin/time -v "$build/test/bench/sbrm_plc_check_bench" "$work/model.yaml" "$repeats" > "$work/alone.txt" 2> "$work/alone.time"
  alone=$(grep -o 'check [0-9.]* s' "$work/alone.txt" | awk '{print $2}')
fi
/usr/bin/time -v tetgen -d "$work/out/model.poly" > "$work/tetgen.txt" 2> "$work/tetgen.time"
tg_wall=$(awk -F': ' '/Elapsed \(wall/ {n = split($2, t, ":"); s = 0; for (i = 1; i <= n; ++i) s = 60 * s + t[i]; print s}' "$work/tetgen.time")
tg_own=$(grep -E "Self-intersection seconds" "$work/tetgen.txt" | awk '{print $NF}')
tg_verdict=$(grep -E "No faces are intersecting|faces are intersecting|intersect" "$work/tetgen.txt" | grep -v Detecting | head -1)
printf 'PLC: %s triangles (%s layers, %s cells per patch edge)\n' "$tris" "$layers" "$cells"
printf 'sbrm check_plc : %.3f s in sbrm build (ok=%s; %s candidate pairs, %s of them left to the full exact tests; sbrm build peak %s)\n' \
  "$ours_s" "$ok" "$pairs" "$full" "$(peak "$work/build.time")"
[ -n "$alone" ] && printf 'check alone    : %.3f s, the fastest of %s (%s; peak %s)\n' "$alone" "$repeats" \
  "$(sed 's/.*fastest of [0-9]*: //' "$work/alone.txt")" "$(peak "$work/alone.time")"
printf 'tetgen -d      : %.3f s own timer, %.3f s wall  (%s; peak %s)\n' "$tg_own" "$tg_wall" "$tg_verdict" "$(peak "$work/tetgen.time")"
printf 'ratio          : %.1fx faster (tetgen -d own timer / ours in sbrm build)\n' "$(echo "$tg_own / $ours_s" | bc -l)"
[ -n "$alone" ] && printf 'ratio alone    : %.1fx faster (tetgen -d own timer / the check alone)\n' "$(echo "$tg_own / $alone" | bc -l)"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
