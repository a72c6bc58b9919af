#!/usr/bin/env bash
# Settle benchmark of issue 3: soilcal vs LIGGGHTS 3.8 vs LAMMPS (Debian packages), same
# problem, same run, interleaved; prints wall time and particle-steps/s for each engine and the
# ratio soilcal / peer, then soilcal alone at several particle counts.
#
# Usage: bench/run_settle.sh [--steps N] [--reps R] [--threads "1 2"] [--no-scaling] [--no-peers]
#                            [--dense] [--dense-rolling-friction MU_R]
#   --dense  also the dense variant (Hertz on the seeded jittered lattice), LIGGGHTS started from
#            the same spheres (--write-data). At mu_r 0.15 soilcal's type A holds the columns
#            (its at-rest limit, R_i) and LIGGGHTS' cdt (no such limit, R*) lets them collapse:
#            other end states. --dense-rolling-friction 0 lets both collapse (like for like).
#   SOILCAL_SETTLE: command printing the settle JSON line (default: the soilcal_bench_settle
#   binary of build-core/ or build/). Needs root for the apt-get install of liggghts / lammps.
# Wall times are the time loop only for every engine ("Loop time" of LIGGGHTS / LAMMPS); CPU
# times are user + sys of each whole process (/usr/bin/time), the fairer number when the machine
# is shared.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
steps=20000
reps=1
threads="1 2"
scaling=1
peers=1
dense=0
dense_mur=0.15
while [[ $# -gt 0 ]]; do
  case "$1" in
    --steps) steps=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --no-scaling) scaling=0; shift ;;
    --no-peers) peers=0; shift ;;
    --dense) dense=1; shift ;;
    --dense-rolling-friction) dense_mur=$2; shift 2 ;;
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
[[ $dense == 1 ]] && $SOILCAL_SETTLE --dense --write-data "$work/settle_dense.data"

# ---- runners: each prints "<loop wall_s> <process cpu_s>" ----
# CPU time (user + sys of the whole process, set-up included: < 1 s for every engine) is the
# fairer measure on a shared machine, where wall time also counts time spent descheduled.
cpu_of() { awk '{print $1 + $2}' "$1"; }
run_soilcal() {  # $1 threads, $2.. extra flags
  local t=$1; shift
  local line
  line=$(/usr/bin/time -f "%U %S" -o "$work/time.txt" $SOILCAL_SETTLE --threads "$t" --steps "$steps" "$@")
  echo "$line" >> "$work/soilcal.jsonl"
  echo "$(python3 -c 'import json,sys; print(json.loads(sys.argv[1])["wall_s"])' "$line") $(cpu_of "$work/time.txt")"
  python3 -c 'import json,sys; d=json.loads(sys.argv[1]); print(d.get("pair_contacts", ""), d.get("wall_contacts", ""))' "$line" > "$work/contacts.txt"
}
loop_time() { grep -m1 "Loop time of" "$1" | awk '{print $4}'; }
run_peer() {  # $1 threads, $2 binary, $3 input, $4.. -var args
  local t=$1 bin=$2 input=$3; shift 3
  local out="$work/peer.out"
  if [[ $t == 1 ]]; then
    (cd "$work" && /usr/bin/time -f "%U %S" -o "$work/time.txt" "$bin" -in "$input" -log none -var nsteps "$steps" "$@" > "$out" 2>&1)
  else
    (cd "$work" && /usr/bin/time -f "%U %S" -o "$work/time.txt" mpirun --allow-run-as-root --oversubscribe -np "$t" "$bin" -in "$input" -log none -var nsteps "$steps" "$@" > "$out" 2>&1)
  fi
  echo "$bin $* threads=$t loop_wall_s=$(loop_time "$out") cpu_s=$(cpu_of "$work/time.txt")" >> "$work/peers.log"
  echo "$(loop_time "$out") $(cpu_of "$work/time.txt")"
}

declare -A best
keep_min() {  # $1 key, $2 value
  local k=$1 v=$2
  if [[ -z "${best[$k]:-}" ]] || python3 -c "import sys; sys.exit(0 if float('$v') < float('${best[$k]}') else 1)"; then best[$k]=$v; fi
}
record() {  # $1 key, $2 wall, $3 cpu
  keep_min "wall-$1" "$2"; keep_min "cpu-$1" "$3"
}

for t in $threads; do
  for ((r = 1; r <= reps; ++r)); do
    read -r w c < <(run_soilcal "$t");          record "soilcal-hertz-$t" "$w" "$c"
    read -r w c < <(run_soilcal "$t" --jkr);    record "soilcal-jkr-$t" "$w" "$c"
    if [[ $dense == 1 ]]; then
      read -r w c < <(run_soilcal "$t" --dense --rolling-friction "$dense_mur");  record "soilcal-dense-$t" "$w" "$c"
    fi
    if [[ $peers == 1 ]]; then
      read -r w c < <(run_peer "$t" liggghts settle_liggghts.in);      record "liggghts-hertz-$t" "$w" "$c"
      read -r w c < <(run_peer "$t" lmp settle_lammps.in -var jkr 0);  record "lammps-hertz-$t" "$w" "$c"
      read -r w c < <(run_peer "$t" lmp settle_lammps.in -var jkr 1);  record "lammps-jkr-$t" "$w" "$c"
      if [[ $dense == 1 ]]; then
        read -r w c < <(run_peer "$t" liggghts settle_dense_liggghts.in -var mur "$dense_mur"); record "liggghts-dense-$t" "$w" "$c"
        grep -B1 "Loop time of" "$work/peer.out" | head -n 1 > "$work/liggghts_dense_contacts.txt" || true
      fi
    fi
  done
done

ps() { python3 -c "print(f'{29791*$steps/float(\"$1\"):.3e}')"; }
ratio() { python3 -c "print(f'{float(\"$1\")/float(\"$2\"):.2f}')"; }
echo
echo "settle, 29,791 spheres, $steps steps, min of $reps run(s); wall = time loop, cpu = whole process"
echo "load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
printf "%-9s %-6s %-7s %9s %9s %14s %10s %10s\n" engine model threads wall_s cpu_s cpu_part_st/s wall_ratio cpu_ratio
for t in $threads; do
  for model in hertz jkr dense; do
    sw=${best["wall-soilcal-$model-$t"]:-}; sc=${best["cpu-soilcal-$model-$t"]:-}
    [[ -n "$sw" ]] && printf "%-9s %-6s %-7s %9.2f %9.2f %14s %10s %10s\n" soilcal "$model" "$t" "$sw" "$sc" "$(ps "$sc")" "-" "-"
    for peer in liggghts lammps; do
      pw=${best["wall-$peer-$model-$t"]:-}; pc=${best["cpu-$peer-$model-$t"]:-}
      [[ -z "$pw" ]] && continue
      printf "%-9s %-6s %-7s %9.2f %9.2f %14s %10s %10s\n" "$peer" "$model" "$t" "$pw" "$pc" "$(ps "$pc")" "$(ratio "$sw" "$pw")" "$(ratio "$sc" "$pc")"
    done
  done
done
echo "soilcal contacts at the last step (pair, wall): $(cat "$work/contacts.txt" 2>/dev/null) (LIGGGHTS: 28,830 pair contacts)"
if [[ $dense == 1 ]]; then
  dense_contacts=$(grep '"dense": true' "$work/soilcal.jsonl" | tail -n 1 | python3 -c 'import json,sys; d=json.loads(sys.stdin.read()); print(d["pair_contacts"], d["wall_contacts"])')
  echo "dense (mu_r $dense_mur): soilcal contacts at the last step (pair, wall) $dense_contacts; LIGGGHTS (step, atoms, contacts of each atom summed: twice the pairs): $(cat "$work/liggghts_dense_contacts.txt" 2>/dev/null)"
fi
echo "every run:"; cat "$work/soilcal.jsonl" "$work/peers.log" 2>/dev/null | sed 's/^/  /'

if [[ $scaling == 1 ]]; then
  echo
  echo "soilcal scaling (1 thread, $steps steps)"
  printf "%10s %10s %10s %16s\n" particles wall_s cpu_s ns/particle-step_cpu
  for n in 10000 30000 100000 300000; do
    line=$($SOILCAL_SETTLE --threads 1 --steps "$steps" --particles "$n")
    python3 -c 'import json,sys; d=json.loads(sys.argv[1]); print("%10d %10.2f %10.2f %16.1f" % (d["particles"], d["wall_s"], d["cpu_s"], 1e9 * d["cpu_s"] / (d["particles"] * d["steps"])))' "$line"
  done
fi
