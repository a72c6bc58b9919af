#!/usr/bin/env bash
# Draft force of the default tillage bin over working depth x speed x seed (issue 18's
# "draft rises with depth and speed"): one JSON line per run from soilcal_bench_tillage, then
# the mean over seeds of each cell with its standard error (docs/MESH.md).
#   bench/tillage_study.sh [build_dir=build] [seeds="1 2 3"] > study.txt
set -euo pipefail
build=${1:-build}
seeds=${2:-"1 2 3"}
bin="$build/bench/soilcal_bench_tillage"
runs=$(mktemp)
trap 'rm -f "$runs"' EXIT
for seed in $seeds; do
  for depth in 0.02 0.03 0.04; do
    for speed in 0.5 1.0; do
      nice "$bin" "$depth" "$speed" "$seed" | tee -a "$runs"
    done
  done
done
echo "# depth_m speed_m_s seeds draft_mean_N draft_se_N (over seeds) mean_cpu_ns_per_particle_step"
python3 - "$runs" <<'PY'
import json, math, sys, collections
cells = collections.defaultdict(list)
for line in open(sys.argv[1]):
    r = json.loads(line)
    cells[(r["depth_m"], r["speed_m_s"])].append(r)
for (d, v), rs in sorted(cells.items()):
    x = [r["draft_N"] for r in rs]
    m = sum(x) / len(x)
    se = math.sqrt(sum((a - m) ** 2 for a in x) / (len(x) - 1) / len(x)) if len(x) > 1 else float("nan")
    ns = sum(r["cpu_ns_per_particle_step"] for r in rs) / len(rs)
    print(f"{d} {v} {len(x)} {m:.3f} {se:.3f} {ns:.1f}")
PY
