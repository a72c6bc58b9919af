#!/usr/bin/env bash
# Settle benchmark of issue 3: soilcal vs LIGGGHTS 3.8 vs LAMMPS (Debian packages), same
# problem, same run, interleaved; prints wall time and particle-steps/s for each engine and the
# ratio soilcal / peer, then soilcal alone at several particle counts.
#
# Usage: bench/run_settle.sh [--steps N] [--reps R] [--threads "1 2"] [--no-scaling] [--no-peers]
#   SOILCAL_SETTLE: command printing the settle JSON line (default: the soilcal_bench_settle
#   binary of build-core/ or build/). Needs root for the apt-get install of liggghts / lammps.
# Wall times are the time-loop only for every engine ("Loop time" of LIGGGHTS / LAMMPS).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
steps=20000
reps=1
threads="1 2"
scaling=1
peers=1
while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --no-scaling) scaling=0; shift ;;
    --no-peers) peers=0; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done

if [[ -z "${SOILCAL_SETTLE:-}" ]]; then
  for b in "$repo/build-core/bench/soilcal_bench_settle" "$repo/build/bench/soilcal_bench_settle"; do
    [[ -x "$b" ]] && SOILCAL_SETTLE="$b" && break
  done
fi
[[ -n "${SOILCAL_SETTLE:-}" ]] || { echo "build soilcal_bench_settle first (cmake --build <dir> --target soilcal_bench_settle)" >&2; exit 1; }

if [[ $peers == 1 ]] && { ! command -v liggghts >/dev/null || ! command -v lmp >/dev/null; }; then
  if [[ $(id -u) == 0 ]]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq liggghts lammps >/dev/null
  else
    echo "liggghts / lmp missing and not root: run with --no-peers or install them" >&2; exit 1
  fi
fi

work=$(mktemp -d /tmp/soilcal-settle.XXXXXX)
trap 'rm -rf "$work"' EXIT
"$here/write_settle_inputs.sh" "$work"

# ---- runners: each prints "<wall_s> <particles>" ----
run_soilcal() {  # $1 threads, $2.. extra flags
  local t=$1; shift
  local line
  line=$($SOILCAL_SETTLE --threads "$t" --steps "$steps" "$@")
  echo "$line" >> "$work/soilcal.jsonl"
  python3 -c 'import json,sys; d=json.loads(sys.argv[1]); print(d["wall_s"], d["particles"], d.get("contacts", ""))' "$line"
}
loop_time() { grep -m1 "Loop time of" "$1" | awk '{print $4}'; }
run_peer() {  # $1 threads, $2 binary, $3 input, $4.. -var args
  local t=$1 bin=$2 input=$3; shift 3
  local out="$work/peer.out"
  if [[ $t == 1 ]]; then
    (cd "$work" && "$bin" -in "$input" -log none -var nsteps "$steps" "$@" > "$out" 2>&1)
  else
    (cd "$work" && mpirun --allow-run-as-root --oversubscribe -np "$t" "$bin" -in "$input" -log none -var nsteps "$steps" "$@" > "$out" 2>&1)
  fi
  echo "$(loop_time "$out") 29791"
  echo "$bin $* threads=$t loop_s=$(loop_time "$out")" >> "$work/peers.log"
}

declare -A best
keep_min() {  # $1 key, $2 value
  local k=$1 v=$2
  if [[ -z "${best[$k]:-}" ]] || python3 -c "import sys; sys.exit(0 if float('$v') < float('${best[$k]}') else 1)"; then best[$k]=$v; fi
}

for t in $threads; do
  for ((r = 1; r <= reps; ++r)); do
    read -r w n c < <(run_soilcal "$t");          keep_min "soilcal-hertz-$t" "$w"; best["contacts-hertz"]=$c
    read -r w n c < <(run_soilcal "$t" --jkr);    keep_min "soilcal-jkr-$t" "$w";   best["contacts-jkr"]=$c
    if [[ $peers == 1 ]]; then
      read -r w n < <(run_peer "$t" liggghts settle_liggghts.in); keep_min "liggghts-hertz-$t" "$w"
      read -r w n < <(run_peer "$t" lmp settle_lammps.in -var jkr 0); keep_min "lammps-hertz-$t" "$w"
      read -r w n < <(run_peer "$t" lmp settle_lammps.in -var jkr 1); keep_min "lammps-jkr-$t" "$w"
    fi
  done
done

ps() { python3 -c "print(f'{29791*$steps/float(\"$1\"):.3e}')"; }
ratio() { python3 -c "print(f'{float(\"$1\")/float(\"$2\"):.2f}')"; }
echo
echo "settle, 29,791 spheres, $steps steps, min of $reps run(s); wall_s = time loop only"
printf "%-9s %-8s %-7s %10s %14s %10s\n" engine model threads wall_s part_steps/s soilcal/peer
for t in $threads; do
  for model in hertz jkr; do
    s=${best["soilcal-$model-$t"]:-}
    [[ -n "$s" ]] && printf "%-9s %-8s %-7s %10.2f %14s %10s\n" soilcal "$model" "$t" "$s" "$(ps "$s")" "-"
    for peer in liggghts lammps; do
      v=${best["$peer-$model-$t"]:-}
      [[ -z "$v" ]] && continue
      printf "%-9s %-8s %-7s %10.2f %14s %10s\n" "$peer" "$model" "$t" "$v" "$(ps "$v")" "$(ratio "$s" "$v")"
    done
  done
done
echo "soilcal contacts at the last step: hertz ${best[contacts-hertz]:-?}, jkr ${best[contacts-jkr]:-?} (pair + wall; LIGGGHTS counts 28,830 pair contacts)"
echo "every run:"; cat "$work/soilcal.jsonl" "$work/peers.log" 2>/dev/null | sed 's/^/  /'

if [[ $scaling == 1 ]]; then
  echo
  echo "soilcal scaling (1 thread, $steps steps)"
  printf "%10s %10s %14s %16s\n" particles wall_s part_steps/s ns/particle-step
  for n in 10000 30000 100000 300000; do
    line=$($SOILCAL_SETTLE --threads 1 --steps "$steps" --particles "$n")
    python3 -c 'import json,sys; d=json.loads(sys.argv[1]); r=d["particle_steps_per_s"]; print("%10d %10.2f %14.3e %16.1f" % (d["particles"], d["wall_s"], r, 1e9 / r))' "$line"
  done
fi
