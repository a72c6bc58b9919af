#!/usr/bin/env bash
# The paper AoR against the dense settle per particle-step, with what sets both costs: the mean
# contacts per particle-step (issue 15; docs/PERFORMANCE.md, "Where the rig's ratio to the settle
# comes from"). Each round runs, one thread, interleaved: `soilcal bench aor --preset paper`, then
# soilcal_bench_settle --dense with Hertz and with --jkr at 5,000 and 20,000 steps. The two runs of
# a settle give its cost at two densities (its first 5,000 steps, and the 15,000 after), a line
# that bench/contact_density.py evaluates at the rig's density. A benchmark, not a test.
#
# Usage: bench/contact_density.sh [BUILD_DIR] [ROUNDS] > LOG; then bench/contact_density.py LOG
set -euo pipefail

build=${1:-build}
rounds=${2:-4}
for r in $(seq "$rounds"); do
  echo "aor $(date +%T) load=$(cut -d' ' -f1 /proc/loadavg) $("$build/service/soilcal" bench aor --preset paper --threads 1)"
  for jkr in "" "--jkr"; do
    for steps in 5000 20000; do
      echo "settle$jkr $steps $(date +%T) load=$(cut -d' ' -f1 /proc/loadavg) \
$("$build/bench/soilcal_bench_settle" --dense $jkr --particles 29791 --steps "$steps" --threads 1)"
    done
  done
done
