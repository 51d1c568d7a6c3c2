#!/usr/bin/env bash
# Benchmark: our exact PLC check against TetGen's own intersection detection (`tetgen -d`) on
# the same .poly, in the same run. Usage: plc_check_vs_tetgen.sh BUILD_DIR [LAYERS] [CELLS]
set -euo pipefail
build=${1:-build}
layers=${2:-9}
cells=${3:-72}
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 "$here/make_layered_model.py" "$work/model.yaml" --layers "$layers" --cells "$cells"
"$build/apps/sbrm" build "$work/model.yaml" -o "$work/out" > "$work/build.txt"
ours=$(/usr/bin/python3 -c "import json; r = json.load(open('$work/out/report.json')); print(r['timings']['plc_check_s'], r['plc']['triangles'], r['plc']['check']['ok'], r['plc']['check']['pairs_tested'])")
read -r ours_s tris ok pairs <<< "$ours"
start=$(date +%s.%N)
tetgen -d "$work/out/model.poly" > "$work/tetgen.txt"
end=$(date +%s.%N)
tg_wall=$(echo "$end - $start" | bc -l)
tg_own=$(grep -E "Self-intersection seconds" "$work/tetgen.txt" | awk '{print $NF}')
tg_verdict=$(grep -E "No faces are intersecting|faces are intersecting|intersect" "$work/tetgen.txt" | grep -v Detecting | head -1)
printf 'PLC: %s triangles (%s layers, %s cells per patch edge)\n' "$tris" "$layers" "$cells"
printf 'sbrm check_plc : %.3f s  (ok=%s, %s candidate pairs tested exactly)\n' "$ours_s" "$ok" "$pairs"
printf 'tetgen -d      : %.3f s own timer, %.3f s wall  (%s)\n' "$tg_own" "$tg_wall" "$tg_verdict"
printf 'ratio          : %.1fx faster (tetgen -d own timer / ours)\n' "$(echo "$tg_own / $ours_s" | bc -l)"
