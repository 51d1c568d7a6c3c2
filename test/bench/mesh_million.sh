#!/usr/bin/env bash
# The paper's model meshed to about a million tets by the same pipeline (its wells included),
# with the timings of every stage: usage mesh_million.sh BUILD_DIR [MAX_VOLUME_M3] [tetgen|cgal] [CGAL_SIZE_M]
# (CGAL: facet, cell and edge size CGAL_SIZE_M, default 10.4 m, about 0.9M tets in ~150 s)
set -euo pipefail
build=${1:-build}
vmax=${2:-580}
mesher=${3:-tetgen}
csize=${4:-10.4}
here=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$here/data/paper/model.yaml" "$work/model.yaml" "$vmax" "$csize" <<'PY'
import re, sys, yaml
class Loader(yaml.SafeLoader):  # YAML 1.2 floats (2.99808e7): PyYAML's 1.1 resolver reads a string
    pass
Loader.add_implicit_resolver("tag:yaml.org,2002:float", re.compile(r"^[-+]?(\d+(\.\d*)?|\.\d+)[eE][-+]?\d+$"),
                             list("-+0123456789."))
m = yaml.load(open(sys.argv[1]), Loader=Loader)
m["mesh"].setdefault("tetgen", {})["max_volume"] = float(sys.argv[3])
h = float(sys.argv[4])
m["mesh"]["cgal"] = {"facet_size": h, "cell_size": h, "edge_size": h, "facet_distance": 2.5, "time_limit": 3600}
yaml.safe_dump(m, open(sys.argv[2], "w"))
PY
/usr/bin/time -v "$build/apps/sbrm" mesh "$work/model.yaml" --mesher "$mesher" -o "$work/out" 2> "$work/time.txt"
grep -E "Maximum resident set size|Elapsed \(wall" "$work/time.txt"
/usr/bin/python3 - "$work/out/report.json" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
t = r["timings"]
mesher = r["mesh"]["mesher"]
print(f"tets {r['mesh']['tets']}, nodes {r['mesh']['nodes']}, {r['mesh']['options']}; slivers below 5 deg "
      f"{r['mesh']['slivers_below_5deg']}; mesher peak memory {r['mesh']['peak_rss_mb']:.0f} MiB")
print("timings [s]: " + ", ".join(f"{k} {v:.3f}" for k, v in t.items()))
print(f"{mesher} {r['mesh']['tets'] / t['mesher_s']:.0f} tets/s; outside the mesher {t['outside_' + mesher + '_s']:.2f} s = "
      f"{100 * t['outside_over_' + mesher]:.0f}% of its time")
q = r["quality"]
print(f"quality: aspect max {q['aspect_ratio']['max']:.3g}, {100 * q['aspect_ratio']['fraction_above_6']:.2f}% above 6, "
      f"dihedral {q['dihedral_deg']['min']:.2f}..{q['dihedral_deg']['max']:.2f} deg; worst volume error "
      f"{r['mesh']['max_volume_rel_error']:.1e}")
PY
