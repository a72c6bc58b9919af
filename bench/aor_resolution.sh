#!/usr/bin/env bash
# Resolution study of issue 14 (docs/RESOLUTION.md): AoR runs of the quick preset rescaled to
# particle radii (bench/aor_resolution_main.cpp), several seeds, at Table 6 and at the PB low /
# high surface energy; one CSV row per run with every heap estimator, then a markdown table of
# mean, seed sd and within-heap spread per estimator between the markers of docs/RESOLUTION.md.
#
# Usage: bench/aor_resolution.sh [--radii "4 3 2.5 2 1.5"] [--seeds "1 2 3 4 5 6"]
#          [--points "table6 gamma-low gamma-high"] [--gamma-exponent 2] [--rolling epsd|type_a] [--csv FILE]
#          [--md FILE] [--heaps DIR] [--no-run]
#   Points: table6, gamma-low, gamma-high (Table 6 with factor I at its PB levels), and liu-pb1 ..
#   liu-pb13: the runs of Liu et al.'s Plackett-Burman design (Table 2; 13 is its centre), read
#   from $SOILCAL_SEED_DIR/paper_tables.json (default ../shared/seed beside the repository).
#   SOILCAL_BENCH_AOR: the bench binary (default build-h4/, build/ of the repo, first found).
# Runs are sequential under `nice`. Each run leaves its result line and its settled heap in
# DIR (default build-h4/aor_heaps, not committed); a run already there is not repeated, so the
# study can be resumed or extended. The CSV is rebuilt from DIR with every heap re-measured by
# the current code (--remeasure: a changed estimator needs no new runs); with DIR empty the
# CSV is kept. --no-run only rebuilds CSV and table. Cost: ~6-20 s CPU per run at 4 mm,
# ~ R^-4 finer (docs/RESOLUTION.md).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
radii="4"
seeds="1 2 3 4 5 6"
points="table6 gamma-low gamma-high"
exponent=2
rolling=epsd
csv="$repo/docs/resolution/aor_resolution.csv"
md="$repo/docs/RESOLUTION.md"
heaps="$repo/build-h4/aor_heaps"
run=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --radii) radii=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    --points) points=$2; shift 2 ;;
    --gamma-exponent) exponent=$2; shift 2 ;;
    --rolling) rolling=$2; shift 2 ;;
    --csv) csv=$2; shift 2 ;;
    --md) md=$2; shift 2 ;;
    --heaps) heaps=$2; shift 2 ;;
    --no-run) run=0; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done

bin=${SOILCAL_BENCH_AOR:-}
if [[ -z "$bin" ]]; then
  for b in "$repo"/build-h4/bench/soilcal_bench_aor_resolution "$repo"/build/bench/soilcal_bench_aor_resolution; do
    [[ -x "$b" ]] && { bin=$b; break; }
  done
fi
[[ $run -eq 0 || -x "$bin" ]] || { echo "no soilcal_bench_aor_resolution binary (set SOILCAL_BENCH_AOR)" >&2; exit 2; }

# the parameter points: Table 6, and Table 6 with factor I at its PB levels
# (core/rigs/soil_parameters.cpp: jkr_surface_energy_J_m2 0.1 / 1.0, Table 6: 0.33)
surface_energy() {
  case "$1" in
    table6) echo 0.33 ;;
    gamma-low) echo 0.1 ;;
    gamma-high) echo 1.0 ;;
    *) echo "unknown point $1 (table6, gamma-low, gamma-high)" >&2; exit 2 ;;
  esac
}

# Liu et al.'s PB run N (1-based, 13 = the centre) as a parameter file: Table 6 with the nine
# factors at the run's coded levels (pb_levels of paper_tables.json)
seed_dir=${SOILCAL_SEED_DIR:-$repo/../shared/seed}
write_pb_params() {
  python3 - "$seed_dir/paper_tables.json" "$1" "$2" <<'EOF'
import json, sys
tables, run, out = json.load(open(sys.argv[1])), int(sys.argv[2]), sys.argv[3]
rows, cols = tables["pb_runs"]["rows"], tables["pb_runs"]["columns"]
if not 1 <= run <= len(rows):
    sys.exit(f"liu-pb{run}: the paper's design has runs 1-{len(rows)}")
params = {}
for letter, coded in zip(cols, rows[run - 1]):
    if letter in tables["pb_levels"]:
        level = tables["pb_levels"][letter]
        params[level["name"]] = (level["low"] + level["high"]) / 2 + coded * (level["high"] - level["low"]) / 2
json.dump(params, open(out, "w"), indent=1)
EOF
}

estimators="sectors silhouette flanks views envelope centroid"
mkdir -p "$(dirname "$csv")" "$heaps"
rolling_arg=()  # EPSD runs call the binary as before (older study binaries have no --rolling)
[[ "$rolling" == epsd ]] || rolling_arg=(--rolling "$rolling")

if [[ $run -eq 1 ]]; then
  for r in $radii; do
    for p in $points; do
      if [[ "$p" == liu-pb* ]]; then
        write_pb_params "${p#liu-pb}" "$heaps/$p.params"
        point_args=(--params "$heaps/$p.params")
        gamma=$(jq .jkr_surface_energy_J_m2 "$heaps/$p.params")
      else
        gamma=$(surface_energy "$p")
        point_args=(--surface-energy "$gamma")
      fi
      for s in $seeds; do
        key="$heaps/r${r}_k${exponent}_${p}_s${s}"
        [[ "$rolling" == epsd ]] || key+="_${rolling}"  # the EPSD runs keep their names
        [[ -s "$key.json" ]] && continue
        echo "radius $r mm, gamma exponent $exponent, $p (gamma $gamma J/m^2), rolling $rolling, seed $s ..." >&2
        nice -n ${SOILCAL_STUDY_NICE:-10} "$bin" --radius-mm "$r" --gamma-exponent "$exponent" "${point_args[@]}" --seed "$s" \
          ${rolling_arg[@]+"${rolling_arg[@]}"} --heap-out "$key.heap" >"$key.tmp" || true
        if [[ -s "$key.tmp" ]]; then
          jq -c --arg r "$r" --arg k "$exponent" --arg p "$p" --arg roll "$rolling" \
            '. + {bench_radius: $r, bench_exponent: $k, bench_point: $p, bench_rolling: $roll}' \
            "$key.tmp" >"$key.json"
          jq -r '"  ok \(.ok), \(.cpu_s | round) s CPU, sectors \(.aor_deg | . * 10 | round / 10) deg"' "$key.json" >&2
        else
          echo "  run failed to start" >&2
        fi
        rm -f "$key.tmp"
      done
    done
  done
fi

# one CSV row per run in $heaps, estimators re-measured on the saved heap
runs=("$heaps"/*.json)
if [[ -e "${runs[0]}" ]]; then
  header="radius_mm,gamma_exponent,rolling,point,surface_energy_J_m2,seed,ok,settled,column_stands,particles,steps,cpu_s,heap_height_mm"
  for e in $estimators; do header+=",${e}_deg,${e}_spread_deg"; done
  {
    echo "$header"
    for f in "${runs[@]}"; do
      heap="${f%.json}.heap"
      measured=$f
      if [[ -s "$heap" && -x "$bin" ]]; then
        measured=$(mktemp)
        "$bin" --remeasure "$heap" >"$measured"
      fi
      jq -r -s --arg est "$estimators" '
        def f: if . == null then "" else tostring end;
        .[0] as $run | .[1] as $m |
        [$run.bench_radius, $run.bench_exponent, ($run.bench_rolling // "epsd"), $run.bench_point, ($run.surface_energy_J_m2|f), ($run.seed|f),
         ($run.ok|f), ($run.settled|f), ($run.column_stands|f), ($run.particles|f), ($run.steps|f), ($run.cpu_s * 100 | round / 100 | f),
         ($m.heap_height_m * 1000 * 100 | round / 100 | f)]
        + ([$est | split(" ")[] as $e | $m.estimators[$e] // {} | [(.deg | f), (.spread_deg | f)]] | add)
        | join(",")' "$f" "$measured"
      [[ "$measured" == "$f" ]] || rm -f "$measured"
    done
  } >"$csv.tmp"
  mv "$csv.tmp" "$csv"
fi
[[ -s "$csv" ]] || { echo "no runs yet ($csv)" >&2; exit 1; }

# the table: per radius, exponent and point, each estimator's mean, seed sd and mean
# within-heap spread over the runs that succeeded
table=$(python3 - "$csv" <<'EOF'
import csv, statistics, sys
from collections import defaultdict
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["ok"] == "true"]
est = ["sectors", "silhouette", "flanks", "views", "envelope", "centroid"]
groups = defaultdict(list)
for r in rows:
    groups[(float(r["radius_mm"]), float(r["gamma_exponent"]), r["point"], r.get("rolling", "epsd"))].append(r)
order = {"table6": 0, "gamma-low": 1, "gamma-high": 2} | {f"liu-pb{n}": 10 + n for n in range(1, 14)}
print("| radius mm | gamma ~ s^K | rolling | point | seeds | CPU s/run | " + " | ".join(est) + " |")
print("|---|---|---|---|---|---|" + "---|" * len(est))
for key in sorted(groups, key=lambda k: (-k[0], k[1], k[3], order.get(k[2], 9))):
    g = groups[key]
    cells = []
    for e in est:
        v = [float(r[e + "_deg"]) for r in g if r[e + "_deg"]]
        sp = [float(r[e + "_spread_deg"]) for r in g if r[e + "_spread_deg"]]
        if not v:
            cells.append("-")
            continue
        sd = statistics.stdev(v) if len(v) > 1 else float("nan")
        spread = statistics.mean(sp) if sp and e not in ("envelope", "centroid") else None
        cells.append(f"{statistics.mean(v):.1f} ± **{sd:.2f}**" + (f" ({spread:.1f})" if spread is not None else ""))
    cpu = statistics.mean(float(r["cpu_s"]) for r in g)
    print(f"| {key[0]:g} | {key[1]:g} | {key[3]} | {key[2]} | {len(g)} | {cpu:.1f} | " + " | ".join(cells) + " |")
EOF
)
begin="<!-- aor_resolution table: begin (bench/aor_resolution.sh writes it) -->"
end="<!-- aor_resolution table: end -->"
if [[ -f "$md" ]] && grep -qF "$begin" "$md"; then
  python3 - "$md" "$begin" "$end" "$table" <<'EOF'
import sys
path, begin, end, table = sys.argv[1:5]
text = open(path).read()
head, rest = text.split(begin, 1)
_, tail = rest.split(end, 1)
open(path, "w").write(head + begin + "\n" + table + "\n" + end + tail)
EOF
  echo "table written into $md" >&2
else
  echo "$table"
fi
