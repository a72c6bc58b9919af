#!/usr/bin/env bash
# The default campaign (the form's defaults: GET /api/defaults, standard preset) through the API, timed
# (issue 14, docs/RESOLUTION.md). Usage: bench/default_campaign.sh BINARY PORT SEED OUT_PREFIX
# Writes OUT.progress (time, state, stage, progress, load), OUT.campaign.json, OUT.parameters.json,
# OUT.report.json and the database OUT.sqlite.
set -u
bin=$1; port=$2; seed=$3; out=$4
db=$out.sqlite; rm -f $db*
$bin serve --port $port --db $db --workers 2 > $out.server.log 2>&1 &
pid=$!
sleep 3
spec=$(curl -s localhost:$port/api/defaults | python3 -c "import json,sys; s=json.load(sys.stdin); s['seed']=$seed; print(json.dumps(s))")
id=$(curl -s -XPOST localhost:$port/api/campaigns -H 'Content-Type: application/json' -d "$spec" | python3 -c "import json,sys; print(json.load(sys.stdin)['id'])")
t0=$(date +%s)
while true; do
  st=$(curl -s localhost:$port/api/campaigns/$id | python3 -c "import json,sys; c=json.load(sys.stdin); print(c['state'], c.get('current_stage'), round(c.get('progress',0),2))")
  echo "$(date +%T) $(( $(date +%s) - t0 ))s $st $(uptime | sed 's/.*average: //')" >> $out.progress
  case "$st" in done*|failed*|cancelled*) break;; esac
  sleep 20
done
curl -s localhost:$port/api/campaigns/$id > $out.campaign.json
curl -s localhost:$port/api/campaigns/$id/parameters > $out.parameters.json
curl -s localhost:$port/api/campaigns/$id/report > $out.report.json
kill $pid
