#!/usr/bin/env bash
# Benchmark (issue #17, target 1): everything sbrm does outside the mesher (parse, sampling,
# surface, PLC, exact check, geometry, wells, quality, conformity, dual figures, writers; the
# improvement stage left out) against TetGen's own time, in one run per mesh: the paper's model as
# it is and at ~1.2M tets (mesh.tetgen.max_volume 580 m^3). Usage: outside_mesher.sh BUILD_DIR [MAX_VOLUME ...]
# (default: 0 = the model's own mesh, and 580). Peak memory by /usr/bin/time -v; the load beside.
set -euo pipefail
build=${1:-build}
shift || true
volumes=("$@")
[ ${#volumes[@]} -eq 0 ] && volumes=(0 580)
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for v in "${volumes[@]}"; do
  /usr/bin/python3 - "$here/data/paper/model.yaml" "$work/model_$v.yaml" "$v" <<'PY'
import re, sys, yaml
class Loader(yaml.SafeLoader):  # YAML 1.2 floats (2.99808e7): PyYAML's 1.1 resolver reads a string
    pass
Loader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(r"^[-+]?(\d+(\.\d*)?|\.\d+)[eE][-+]?\d+$"),
                             list("-+0123456789."))
m = yaml.load(open(sys.argv[1]), Loader=Loader)
if float(sys.argv[3]) > 0:
    m["mesh"].setdefault("tetgen", {})["max_volume"] = float(sys.argv[3])
yaml.safe_dump(m, open(sys.argv[2], "w"))
PY
  load=$(cut -d' ' -f1-3 /proc/loadavg)
  /usr/bin/time -v "$build/apps/sbrm" mesh "$work/model_$v.yaml" -o "$work/out_$v" > "$work/out_$v.txt" 2> "$work/time_$v.txt"
  /usr/bin/python3 - "$work/out_$v/report.json" "$work/time_$v.txt" "$v" "$load" <<'PY'
import json, re, sys
r = json.load(open(sys.argv[1]))
t = r["timings"]
peak = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", open(sys.argv[2]).read()).group(1)) / 1024
label = "paper model" if float(sys.argv[3]) == 0 else f"paper model, max_volume {sys.argv[3]} m^3"
print(f"{label}: {r['mesh']['tets']} tets, {r['mesh']['nodes']} nodes ({r['mesh']['options']}); load before {sys.argv[4]}")
before = ["parse_s", "sampling_s", "surface_mesh_s", "plc_s", "plc_check_s", "plc_geometry_s", "wells_s"]
after = ["quality_s", "conformity_s", "dual_s", "write_s"]
print("  before the mesher [s]: " + ", ".join(f"{k[:-2]} {t[k]:.3f}" for k in before if k in t))
print(f"  TetGen {t['tetgen_s']:.3f} s; improvement {t.get('improve_s', 0) + t.get('improve_check_s', 0):.3f} s (left out)")
print("  after [s]: " + ", ".join(f"{k[:-2]} {t[k]:.3f}" for k in after if k in t) +
      " (write_s: from the mesh to the last file, the measuring inside it)")
print(f"  outside TetGen {t['outside_tetgen_s']:.3f} s = {100 * t['outside_over_tetgen']:.1f}% of TetGen's time "
      f"(target: at most 10%); whole process peak {peak:.0f} MiB, TetGen's {r['mesh']['peak_rss_mb']:.0f} MiB")
PY
done
