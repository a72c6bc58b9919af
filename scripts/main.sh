#!/usr/bin/env bash
# Set up, build and run soilcal's main job (the README's first command): print the analysis of
# the paper's Box-Behnken table, then start the calibration service and print its page's URL.
# SOILCAL_PORT, SOILCAL_DB and SOILCAL_WORKERS override the defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
SOILCAL_EXTRA="web ${SOILCAL_EXTRA:-}" scripts/setup.sh
scripts/vendor_web.sh
scripts/build.sh
echo "== The paper's Box-Behnken table (Table 5), analysed: ANOVA, diagnosis, solutions for 44.32 deg =="
build/service/soilcal doe analyze docs/examples/paper_bb_runs.csv --model quadratic \
  --response aor_deg --diagnose --target 44.32 --levels D:0.45:0.75,E:0.15:0.25,I:0.325:0.725
echo
echo "== The calibration service (Ctrl-C stops it; campaigns survive restarts in ${SOILCAL_DB:-soilcal.sqlite}) =="
exec build/service/soilcal serve --port "${SOILCAL_PORT:-8080}" --db "${SOILCAL_DB:-soilcal.sqlite}" \
  ${SOILCAL_WORKERS:+--workers "$SOILCAL_WORKERS"}
