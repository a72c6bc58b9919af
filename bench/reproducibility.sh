#!/usr/bin/env bash
# Which changes of machine keep a campaign's bits (issue 11; results in docs/REPRODUCIBILITY.md).
# Builds the engine and statistics twice, for two target ISAs (default x86-64-v3 and x86-64-v4,
# i.e. a CPU without and one with AVX-512 building with -march=native), then compares bit for bit:
#   1. one quick AoR run (the engine: packing, contacts, integration, heap measure),
#   2. the quadratic fit and target solutions of the paper's Box-Behnken table (Eigen + NLopt),
#   3. both again with glibc's dispatch told the CPU lacks AVX-512, and lacks FMA/AVX2.
# usage: bench/reproducibility.sh [ISA_A] [ISA_B]   (needs a CPU that runs both; ~10 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
a=${1:-x86-64-v3}
b=${2:-x86-64-v4}
work=${SOILCAL_REPRO_DIR:-/tmp/soilcal_repro}
mkdir -p "$work"
for isa in "$a" "$b"; do
  cmake -S . -B "$work/build-$isa" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF -DSOILCAL_ARCH="$isa" >/dev/null
  cmake --build "$work/build-$isa" -j"$(nproc)" --target soilcal_bench_rig soilcal_bench_doe_bits >/dev/null
done
rig() { "$work/build-$1/bench/soilcal_bench_rig" aor --preset quick --seed 1 | python3 -c \
  'import json,sys; r=json.load(sys.stdin); print(r["steps"], repr(r["aor_deg"]), r["sectors_deg"], "cpu", r["cpu_s"], "s")'; }
doe() { "$work/build-$1/bench/soilcal_bench_doe_bits" docs/examples/paper_bb_runs.csv 44.32; }
no_avx512="glibc.cpu.hwcaps=-AVX512F,-AVX512VL,-AVX512DQ,-AVX512BW,-AVX512CD"
no_fma="glibc.cpu.hwcaps=-FMA,-AVX2"
same() { if [ "$1" = "$2" ]; then echo "identical"; else echo "DIFFERENT"; fi; }

rig_a=$(rig "$a"); rig_b=$(rig "$b")
rig_a_masked=$(GLIBC_TUNABLES=$no_avx512 rig "$a"); rig_a_nofma=$(GLIBC_TUNABLES=$no_fma rig "$a")
doe_a=$(doe "$a"); doe_b=$(doe "$b")
doe_a_nofma=$(GLIBC_TUNABLES=$no_fma doe "$a")
strip() { sed 's/ cpu .*//' <<<"$1"; }
echo "quick AoR, seed 1, Table 6:"
echo "  $a: $rig_a"
echo "  $b: $rig_b"
echo "  engine $a vs $b: $(same "$(strip "$rig_a")" "$(strip "$rig_b")")"
echo "  engine $a vs $a with AVX-512 hidden from glibc: $(same "$(strip "$rig_a")" "$(strip "$rig_a_masked")")"
echo "  engine $a vs $a with FMA/AVX2 hidden from glibc: $(same "$(strip "$rig_a")" "$(strip "$rig_a_nofma")")"
echo "paper Box-Behnken fit and solutions for 44.32 deg:"
echo "  statistics $a vs $b: $(same "$doe_a" "$doe_b")"
echo "  statistics $a vs $a with FMA/AVX2 hidden from glibc: $(same "$doe_a" "$doe_a_nofma")"
if [ "$doe_a" != "$doe_b" ]; then
  echo "  first solution, $a: $(grep -m1 solution <<<"$doe_a")"
  echo "  first solution, $b: $(grep -m1 solution <<<"$doe_b")"
fi
