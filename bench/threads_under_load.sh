#!/usr/bin/env bash
# Two threads against one, with the second core idle and loaded (issue 15): runs the dense settle
# (soilcal_bench_settle --dense) and the quick AoR rig (soilcal_bench_rig aor --short) with
# --threads 1 and 2, interleaved, with and without a busy loop pinned to the last CPU; prints the
# minimum wall time of each case (with that run's CPU time) and the ratio 2 threads / 1 thread.
# A benchmark, not a test: the "done when" of issue 15 is ratio <= 1.10 with the core loaded.
# The engine's threads are its own (core/thread_team.hpp: spin briefly, then sleep on a futex; the
# caller runs every task no worker has claimed), so no OMP_WAIT_POLICY is needed.
#
# Usage: bench/threads_under_load.sh [--steps N] [--reps R] [--particles N] [--no-aor] [--no-settle]
#   SOILCAL_SETTLE, SOILCAL_RIG: the binaries (default: build-engine/, build-core/ or build/ bench dirs)
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
steps=5000
reps=2
particles=29791
workloads="settle aor"
while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --particles) particles=$2; shift 2 ;;
    --no-aor) workloads=${workloads/aor/}; shift ;;
    --no-settle) workloads=${workloads/settle/}; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
find_bin() {  # name
  for d in build-engine build-core build; do
    [[ -x "$repo/$d/bench/$1" ]] && { echo "$repo/$d/bench/$1"; return; }
  done
}
SOILCAL_SETTLE=${SOILCAL_SETTLE:-$(find_bin soilcal_bench_settle)}
SOILCAL_RIG=${SOILCAL_RIG:-$(find_bin soilcal_bench_rig)}
[[ -n "$SOILCAL_SETTLE" && -n "$SOILCAL_RIG" ]] || { echo "build soilcal_bench_settle and soilcal_bench_rig first" >&2; exit 1; }
last_cpu=$(( $(nproc) - 1 ))

busy_pid=""
stop_busy() {  # (wait returns the loop's 143: not an error under set -e)
  if [[ -n "$busy_pid" ]]; then kill "$busy_pid" 2>/dev/null || true; wait "$busy_pid" 2>/dev/null || true; fi
  busy_pid=""
}
trap stop_busy EXIT

# one run: prints its wall_s (settle: the time loop; aor: the whole run) and cpu_s (user + sys of
# the process, all threads: with two threads also the time a worker spins between loops)
run() {  # workload threads
  case "$1" in
    settle) "$SOILCAL_SETTLE" --dense --particles "$particles" --steps "$steps" --threads "$2" ;;
    # --short stops before the heap has flanks: the rig reports "ok": false and exits non-zero
    aor) "$SOILCAL_RIG" aor --preset quick --seed 1 --short --threads "$2" || true ;;
  esac | grep -o '"\(wall\|cpu\)_s": *[0-9.e+-]*' | head -2 | sed 's/.*: *//' | tr '\n' ' '
}

declare -A best cpu
echo "# $(date -u +%FT%TZ) load: $(cut -d' ' -f1-3 /proc/loadavg); settle: $particles spheres, $steps steps; aor: quick, seed 1, --short; min of $reps"
for load in idle loaded; do
  if [[ $load == loaded ]]; then
    taskset -c "$last_cpu" sh -c 'while :; do :; done' &
    busy_pid=$!
  fi
  for ((r = 0; r < reps; ++r)); do
    for w in $workloads; do
      for t in 1 2; do
        read -r s c <<<"$(run "$w" "$t")"
        key="$w/$load/$t"
        if [[ -z "${best[$key]:-}" ]] || awk "BEGIN{exit !($s < ${best[$key]})}"; then best[$key]=$s cpu[$key]=$c; fi
        echo "run $key: $s s wall, $c s cpu (load $(cut -d' ' -f1 /proc/loadavg))"
      done
    done
  done
  stop_busy
done
echo "# workload | second core | 1 thread s (cpu) | 2 threads s (cpu) | 2 / 1 (wall)"
for w in $workloads; do
  for load in idle loaded; do
    one=${best[$w/$load/1]} two=${best[$w/$load/2]}
    printf '%s | %s | %.2f (%.2f) | %.2f (%.2f) | %.2f\n' "$w" "$load" "$one" "${cpu[$w/$load/1]}" "$two" \
      "${cpu[$w/$load/2]}" "$(awk "BEGIN{print $two / $one}")"
  done
done
echo "# end load: $(cut -d' ' -f1-3 /proc/loadavg)"
