#!/usr/bin/env bash
# Report and dashboard cost against fetching the same data from the API (docs/benchmarks.md,
# "Report and dashboard"). Same database, same machine, same script:
#   A. `clearance report DB --all` (HTML only), median of RUNS runs;
#   B. baseline: every JSON document the report reads, fetched with curl from `clearance serve`
#      on the same file (campaigns, per stage the maps of each criterion, probabilities, mu,
#      samples pages, HIL runs and every run), one pass, median of RUNS passes;
#   C. the dashboard's first render in headless Chromium: performance.now() when its last
#      request of the first drawing was answered (data-settled-ms), median of RUNS loads.
# Usage: tests/bench/report/bench_report.sh CLEARANCE_EXE DB [RUNS]
set -euo pipefail
exe="$1"; db="$2"; runs="${3:-5}"
work="$(mktemp -d)"
server_pid=""
cleanup() { [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null; wait 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
median() { sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
now_ms() { date +%s%3N; }

# A. report generation
for _ in $(seq "$runs"); do
  t0=$(now_ms); "$exe" report "$db" --all --out "$work/r.html" >/dev/null; t1=$(now_ms)
  echo $((t1 - t0))
done > "$work/a"
size=$(stat -c %s "$work/r.html")

# The server on the same file.
"$exe" serve --db "$db" --listen 127.0.0.1:0 > "$work/serve.out" 2>&1 &
server_pid=$!
for _ in $(seq 200); do grep -q 'serving http' "$work/serve.out" && break; sleep 0.05; done
base="$(grep -o 'http://127.0.0.1:[0-9]*' "$work/serve.out" | head -1)"
[ -n "$base" ] || { echo "bench_report: serve did not start" >&2; cat "$work/serve.out" >&2; exit 1; }

# B. the JSON the report reads (the URL list is built once, outside the timing).
python3 - "$base" > "$work/urls" <<'PY'
import json, sys, urllib.request
base = sys.argv[1] + "/api/v1"
get = lambda p: json.load(urllib.request.urlopen(base + p))
urls = []
for c in get("/campaigns?limit=500")["items"]:
    cid = c["id"]; urls.append(f"/campaigns/{cid}")
    for s in get(f"/campaigns/{cid}")["stages"]:
        sid, n, m = s["id"], s["counts"], s["method"]
        st = f"/campaigns/{cid}/methods/{sid}"
        names = [p["name"] for p in s["parameters"]]
        if len(names) >= 2 and m not in ("hil", "mu") and (n["boxes"] or n["samples"]):
            for crit in [""] + ([] if n["boxes"] or m == "nominal" or len(s["criteria"]) < 2 else s["criteria"]):
                urls.append(f"{st}/map?x={names[0]}&y={names[1]}&limit=10000" + (f"&criterion={crit}" if crit else ""))
        if n["samples"]:
            for off in range(0, n["samples"], 1000):
                urls.append(f"{st}/samples?verdict=all&limit=1000&offset={off}")
        if n["probabilities"]: urls.append(f"{st}/probabilities")
        if n["mu_points"]: urls.append(f"{st}/mu")
        if n["hil_runs"]:
            urls.append(f"{st}/hil-runs?limit=1000")
            for r in get(f"{st}/hil-runs?limit=1000")["items"]: urls.append(f"/hil-runs/{r['id']}")
for u in urls: print(base + u)
PY
nurls=$(wc -l < "$work/urls")
for _ in $(seq "$runs"); do
  t0=$(now_ms); xargs -a "$work/urls" curl -sf -o /dev/null; t1=$(now_ms)
  echo $((t1 - t0))
done > "$work/b"

# C. the dashboard's first render (newest campaign, as a user opening the page sees it).
for i in $(seq "$runs"); do
  timeout 60 chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --disable-extensions --user-data-dir="$work/prof$i" \
    --window-size=1400,900 --virtual-time-budget=20000 --dump-dom "$base/" 2>/dev/null |
    grep -o 'data-settled-ms="[0-9]*"' | tail -1 | grep -o '[0-9]*' || echo NA
done > "$work/c"

a=$(median < "$work/a"); b=$(median < "$work/b"); c=$(grep -v NA "$work/c" | median)
echo "database: $db ($(stat -c %s "$db") bytes); runs: $runs"
echo "A report generation (clearance report --all, HTML $size bytes): median ${a} ms  [$(paste -sd' ' "$work/a")]"
echo "B the same JSON from the API ($nurls requests, curl): median ${b} ms  [$(paste -sd' ' "$work/b")]"
echo "C dashboard first render (Chromium, to the last answer): median ${c} ms  [$(paste -sd' ' "$work/c")]"
awk -v a="$a" -v b="$b" -v c="$c" 'BEGIN {printf "ratios: report / API fetch = %.2f; dashboard first render / API fetch = %.2f\n", a / b, c / b}'
