#!/usr/bin/env bash
# Set up, build and run soilcal's main job (the README's first command). For now: the analysis
# of the paper's Box-Behnken table (ANOVA, diagnosis, solutions for AoR = 44.32 deg).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/service/soilcal doe analyze docs/examples/paper_bb_runs.csv --model quadratic \
  --response aor_deg --diagnose --target 44.32 --levels D:0.45:0.75,E:0.15:0.25,I:0.325:0.725
