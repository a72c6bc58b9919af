#!/usr/bin/env bash
# The quick AoR over seeds, for one or two engine builds, interleaved (issue 15): an engine change
# that is not bitwise moves each seed's angle by up to a replicate (granular chaos), so "physics
# unchanged" is a statement about the distribution over seeds, not about one run.
#
# Usage: bench/aor_seeds.sh [--seeds "1 2 3 4 5 6"] [--preset quick] [--threads 1] RIG_BIN [RIG_BIN_2]
#   RIG_BIN: a soilcal_bench_rig binary (e.g. an old build's copy and the current one)
# Prints one line per run (binary, seed, angle, CPU s, steps), then per binary the mean and sd of
# the angle and the total CPU time, and for two binaries Welch's t of the difference of means.
set -euo pipefail

seeds="1 2 3 4 5 6"
preset=quick
threads=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --seeds) seeds=$2; shift 2 ;;
    --preset) preset=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --*) echo "unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[[ $# -ge 1 ]] || { echo "usage: $0 [--seeds S] [--preset P] [--threads N] RIG_BIN [RIG_BIN_2]" >&2; exit 2; }
bins=("$@")

field() { grep -o "\"$1\": *[0-9.e+-]*" | head -1 | sed 's/.*: *//'; }  # the first (top-level) one
echo "# $(date -u +%FT%TZ) load: $(cut -d' ' -f1-3 /proc/loadavg); preset $preset, threads $threads, seeds $seeds"
results=$(mktemp)
trap 'rm -f "$results"' EXIT
for s in $seeds; do
  for b in "${bins[@]}"; do
    out=$(nice "$b" aor --preset "$preset" --seed "$s" --threads "$threads")
    line="$b $s $(field aor_deg <<<"$out") $(field cpu_s <<<"$out") $(field steps <<<"$out")"
    echo "$line" | tee -a "$results"
  done
done
awk '{ n[$1]++; x[$1] += $3; xx[$1] += $3 * $3; c[$1] += $4 }
  END {
    k = 0
    for (b in n) {
      m = x[b] / n[b]; v = n[b] > 1 ? (xx[b] - n[b] * m * m) / (n[b] - 1) : 0
      printf "%s: mean %.2f deg, sd %.2f, n %d, CPU %.1f s\n", b, m, sqrt(v), n[b], c[b]
      k++; mm[k] = m; vv[k] = v; nn[k] = n[b]
    }
    if (k == 2) printf "difference of means %.2f deg, Welch t %.2f\n", mm[2] - mm[1], (mm[2] - mm[1]) / sqrt(vv[1] / nn[1] + vv[2] / nn[2])
  }' "$results"
