#!/usr/bin/env bash
# Issue 16's hidden-effect study (docs/EVIDENCE.md, "The loop on engine data"): `soilcal synth`
# data with bonds at 6e4, 1.6e5 and 3.5e5 Pa, surface energy 0.6 and 0.8 J/m^2, rolling friction
# 0.25 and nothing hidden, 3 specimens per normal stress, every catalogue candidate offered, each
# run as a validation campaign through the real service (tests/service/hidden_effect_test.cpp,
# HiddenEffectStudy, disabled in CI). 15-60 min of CPU on 2 cores (quick).
#
# Usage: bench/hidden_effects.sh [--build DIR] [--case SUBSTRING] [--ci] [--only-ci] [--keep DIR]
#                                [--seed-offset K] [--preset P]
#   --build  the build directory holding tests/service/hidden_effect_tests (default build/)
#   --case   only the cases whose name contains SUBSTRING (e.g. "bonds 6e4", "nothing")
#   --ci     also (first) the CI cases, HiddenEffects.*, in the same database: the study then
#            reuses their base-model runs
#   --only-ci  the CI cases alone
#   --seed-offset  add K to every synthetic-data seed (the CI's are 101-103): the same cases on
#            data the loop was not tuned to; each offset keeps its own data files
#   --preset the rig preset of the data and the campaigns (default: the test's, quick)
#   --keep   where the database and the synthetic data are kept (default DIR/hidden_effects):
#            a rerun reuses every run and data set already there, so the study can be resumed
# The log (one block per campaign: outcome, failed tests, each candidate's criterion, interval,
# bound flag and signature precision) goes to KEEP/study.log.
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/.." && pwd)
build="$repo/build"
only=""
ci=0
keep=""
offset=0
preset=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --case) only=$2; shift 2 ;;
    --ci) ci=1; shift ;;
    --only-ci) ci=2; shift ;;
    --seed-offset) offset=$2; shift 2 ;;
    --preset) preset=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
keep=${keep:-$build/hidden_effects}
binary="$build/tests/service/hidden_effect_tests"
[[ -x $binary ]] || { echo "no $binary: build the target hidden_effect_tests" >&2; exit 1; }
mkdir -p "$keep"

filter="HiddenEffectStudy.*"
[[ $ci == 1 ]] && filter="HiddenEffects.*:$filter"
[[ $ci == 2 ]] && filter="HiddenEffects.*"
data="$keep/data_offset_$offset"
mkdir -p "$data"
SOILCAL_HIDDEN_DB="$keep/hidden_effects.sqlite" SOILCAL_HIDDEN_DATA="$data" SOILCAL_HIDDEN_CASE="$only" \
  SOILCAL_HIDDEN_SEED_OFFSET="$offset" SOILCAL_HIDDEN_PRESET="$preset" \
  nice "$binary" --gtest_also_run_disabled_tests --gtest_filter="$filter" 2>&1 | tee -a "$keep/study.log"
