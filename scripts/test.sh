#!/usr/bin/env bash
# Set up, build and run every test (the README's test command; .ci/run calls it).
set -euo pipefail
cd "$(dirname "$0")/.."
SOILCAL_EXTRA="browser ${SOILCAL_EXTRA:-}" scripts/setup.sh
scripts/vendor_web.sh
scripts/build.sh -DSOILCAL_WERROR=ON
# The seed data sits beside the project (../shared/seed); tests find it through this variable.
export SOILCAL_SEED_DIR="${SOILCAL_SEED_DIR:-$(cd .. && pwd)/shared/seed}"
ctest --test-dir build --output-on-failure -j"$(nproc)"
