#!/usr/bin/env bash
# Set up, build and run every test (the README's test command; .ci/run calls it).
set -euo pipefail
cd "$(dirname "$0")/.."
# browser: chromium for the page test; peers: LAMMPS and LIGGGHTS for the live engine comparisons
SOILCAL_EXTRA="browser peers ${SOILCAL_EXTRA:-}" scripts/setup.sh
# Fail fast, before the build: clang-format on the changed C++ files, no line over 120 columns.
scripts/check_format.sh
scripts/vendor_web.sh
scripts/build.sh -DSOILCAL_WERROR=ON
# The seed data sits beside the project (../shared/seed); tests find it through this variable.
export SOILCAL_SEED_DIR="${SOILCAL_SEED_DIR:-$(cd .. && pwd)/shared/seed}"
# A real single-node Slurm cluster for the Slurm executor's tests (root only; in CI it must come
# up, elsewhere those tests skip and say why).
if [ "$(id -u)" -eq 0 ]; then
  if scripts/slurm_ci.sh start; then
    trap 'scripts/slurm_ci.sh stop || true' EXIT
  elif [ "${CI:-}" = true ]; then
    echo "test.sh: the Slurm cluster did not start" >&2
    exit 1
  fi
fi
ctest --test-dir build --output-on-failure -j"$(nproc)"
