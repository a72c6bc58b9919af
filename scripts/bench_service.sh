#!/usr/bin/env bash
# Service benchmarks (issue 5), on loopback only:
#  1. campaign throughput with 1 and 2 workers: points per minute over the screening stage of
#     a quick campaign (13 runs), and the speed-up;
#  2. API latency (p50, p99) of GET /api/campaigns/{id} under 50 concurrent clients (wrk, bounded
#     to 15 s) while 2 simulations run.
# usage: scripts/bench_service.sh [BUILD_DIR] [latency]   (prints a Markdown table; with
#        "latency" only part 2)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
only=${2:-all}
bin=$build/service/soilcal
command -v wrk >/dev/null || { echo "installing wrk" >&2; DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk >/dev/null; }
tmp=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$tmp"' EXIT

start_server() {  # workers port
  "$bin" serve --port "$2" --db "$tmp/w$1.sqlite" --workers "$1" > "$tmp/server$1.log" 2>&1 &
  server_pid=$!
  for _ in $(seq 100); do curl -sf "localhost:$2/api/health" >/dev/null && return; sleep 0.1; done
  echo "server did not start" >&2; exit 1
}
submit() { curl -sf -XPOST "localhost:$1/api/campaigns" -H 'Content-Type: application/json' -d '{"name": "bench", "seed": 3}' >/dev/null; }
pb_done() { curl -sf "localhost:$1/api/campaigns/1/stages/pb" | python3 -c 'import json,sys; print(json.load(sys.stdin)["state"])' 2>/dev/null || echo none; }

[ "$only" = latency ] || {
echo "| workers | screening runs | wall (s) | points / min | speed-up |"
echo "|---|---|---|---|---|"
base=""
for w in 1 2; do
  port=$((18080 + w))
  start_server "$w" "$port"
  t0=$(date +%s.%N)
  submit "$port"
  until [ "$(pb_done "$port")" = done ]; do sleep 1; done
  t1=$(date +%s.%N)
  kill "$server_pid"; wait "$server_pid" 2>/dev/null || true
  wall=$(python3 -c "print(round($t1 - $t0, 1))")
  ppm=$(python3 -c "print(round(13 * 60 / ($t1 - $t0), 2))")
  [ -z "$base" ] && base=$ppm
  echo "| $w | 13 | $wall | $ppm | $(python3 -c "print(round($ppm / $base, 2))") |"
done
}

port=18090
start_server 2 "$port"
submit "$port"
until curl -sf "localhost:$port/api/campaigns/1/points" | python3 -c 'import json,sys; p=json.load(sys.stdin)["points"]; sys.exit(0 if sum(x["status"]=="running" for x in p)>=2 else 1)'; do sleep 0.5; done
echo
echo "GET /api/campaigns/1, 50 connections, 15 s, 2 simulations running:"
wrk -t2 -c50 -d15s --latency "http://127.0.0.1:$port/api/campaigns/1" | grep -E "Latency|50%|90%|99%|Requests/sec"
