#!/usr/bin/env bash
# Two threads against one, on an idle second core and on a loaded one (issue 15): runs the dense
# settle (soilcal_bench_settle --dense) with --threads 1 and 2, interleaved, with and without a
# busy loop pinned to the last CPU, for libgomp's default wait policy and OMP_WAIT_POLICY=passive;
# prints the minimum wall time of each case and the ratio 2 threads / 1 thread.
# A benchmark, not a test: the "done when" of issue 15 is ratio <= 1.10 with the core loaded.
#
# Usage: bench/threads_under_load.sh [--steps N] [--reps R] [--particles N]
#   SOILCAL_SETTLE: the settle binary (default: build-h2/, build-core/ or build/ bench dirs)
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
steps=5000
reps=2
particles=29791
while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --particles) particles=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
if [[ -z "${SOILCAL_SETTLE:-}" ]]; then
  for b in "$repo/build-h2/bench/soilcal_bench_settle" "$repo/build-core/bench/soilcal_bench_settle" \
           "$repo/build/bench/soilcal_bench_settle"; do
    [[ -x "$b" ]] && SOILCAL_SETTLE="$b" && break
  done
fi
[[ -n "${SOILCAL_SETTLE:-}" ]] || { echo "build soilcal_bench_settle first" >&2; exit 1; }
last_cpu=$(( $(nproc) - 1 ))

busy_pid=""
stop_busy() { [[ -n "$busy_pid" ]] && kill "$busy_pid" 2>/dev/null && wait "$busy_pid" 2>/dev/null; busy_pid=""; }
trap stop_busy EXIT

# one run: prints its wall_s (the time loop)
run() {  # policy threads
  local env=()
  [[ $1 == passive ]] && env=(OMP_WAIT_POLICY=passive)
  env "${env[@]}" "$SOILCAL_SETTLE" --dense --particles "$particles" --steps "$steps" --threads "$2" |
    sed -n 's/.*"wall_s": *\([0-9.e+-]*\).*/\1/p'
}

declare -A best
echo "# $(date -u +%FT%TZ) load: $(cut -d' ' -f1-3 /proc/loadavg); $particles spheres, $steps steps, min of $reps"
for load in idle loaded; do
  if [[ $load == loaded ]]; then
    taskset -c "$last_cpu" sh -c 'while :; do :; done' &
    busy_pid=$!
  fi
  for ((r = 0; r < reps; ++r)); do
    for policy in default passive; do
      for t in 1 2; do
        w=$(run "$policy" "$t")
        key="$load/$policy/$t"
        if [[ -z "${best[$key]:-}" ]] || awk "BEGIN{exit !($w < ${best[$key]})}"; then best[$key]=$w; fi
        echo "run $key: $w s"
      done
    done
  done
  stop_busy
done
echo "# second core | wait policy | 1 thread s | 2 threads s | 2 / 1"
for load in idle loaded; do
  for policy in default passive; do
    one=${best[$load/$policy/1]} two=${best[$load/$policy/2]}
    printf '%s | %s | %.2f | %.2f | %.2f\n' "$load" "$policy" "$one" "$two" "$(awk "BEGIN{print $two / $one}")"
  done
done
echo "# end load: $(cut -d' ' -f1-3 /proc/loadavg)"
