#!/usr/bin/env bash
# The AoR rig against LAMMPS on the same settled fill (issue 15; docs/PERFORMANCE.md, "The AoR
# against LAMMPS"): soilcal_bench_aor_lammps per preset and seed, one JSON line each, appended
# to OUT. Installs Debian's lammps when `lmp` is missing (root).
#   bench/aor_lammps.sh BUILD_DIR OUT [--presets "quick paper"] [--seeds "1 2 3"]
set -euo pipefail
build=${1:?build dir}
out=${2:?output file}
shift 2
presets="quick"
seeds="1"
while [ $# -gt 0 ]; do
  case $1 in
    --presets) presets=$2; shift 2 ;;
    --seeds) seeds=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
command -v lmp > /dev/null || apt-get install -y lammps > /dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for p in $presets; do
  for s in $seeds; do
    echo "# $p seed $s $(date -u +%H:%M) load $(cut -d' ' -f1 /proc/loadavg)" >&2
    "$build/bench/soilcal_bench_aor_lammps" --preset "$p" --seed "$s" --dir "$work/$p-$s" >> "$out"
  done
done
