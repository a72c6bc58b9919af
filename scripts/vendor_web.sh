#!/usr/bin/env bash
# Vendor the page's charting library (plotly.js from npm) into web/vendor, and playwright-core
# for the page test. Needs node and npm (scripts/setup.sh installs them when missing).
set -euo pipefail
cd "$(dirname "$0")/../web"
if [ ! -f node_modules/plotly.js-dist-min/plotly.min.js ] || [ ! -d node_modules/playwright-core ]; then
  npm install --no-audit --no-fund --loglevel=error
fi
mkdir -p vendor
cp node_modules/plotly.js-dist-min/plotly.min.js vendor/plotly.min.js
