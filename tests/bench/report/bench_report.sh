#!/usr/bin/env bash
# Report and dashboard cost against fetching the same data from the API (docs/benchmarks.md,
# "Report and dashboard"). Same database, same machine, same script:
#   A. `clearance report DB --all` (HTML only), median of RUNS runs;
#   B. baseline: every JSON document the report reads, fetched by one client from `clearance serve`
#      on the same file (campaigns, per stage the maps of each criterion, probabilities, mu,
#      samples pages, HIL runs and every run), one pass, median of RUNS passes;
#   C. the dashboard's first render in headless Chromium (wall time minus a blank page's), median
#      of RUNS loads.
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
  python3 - "$work/urls" <<'PY'
import sys, time, urllib.request
urls = open(sys.argv[1]).read().split()
t0 = time.monotonic()
for u in urls: urllib.request.urlopen(u).read()
print(round(1000 * (time.monotonic() - t0)))
PY
done > "$work/b"

# C. the dashboard's first render: wall time of a headless Chromium that loads the page and
# stops when it is idle (virtual time runs ahead only while nothing is pending: fetches and
# drawing take real time), minus the same for a blank page (start-up and teardown). The budget
# (5 s) is below the page's 10 s refresh, so nothing is fetched twice.
chrome() {
  local t0 t1
  t0=$(now_ms)
  timeout 60 chromium --headless --no-sandbox --disable-gpu --no-first-run --disable-background-networking \
    --disable-component-update --disable-sync --disable-extensions --user-data-dir="$work/prof" \
    --window-size=1400,900 --virtual-time-budget=5000 --dump-dom "$1" > "$work/dom" 2>/dev/null
  t1=$(now_ms)
  echo $((t1 - t0))
}
echo '<!doctype html><title>blank</title>' > "$work/blank.html"
chrome "file://$work/blank.html" >/dev/null  # first start creates the profile
for view in "" "#campaign=1"; do
  for _ in $(seq "$runs"); do
    blank=$(chrome "file://$work/blank.html")
    page=$(chrome "$base/$view")
    grep -q 'data-ready="1"' "$work/dom" || { echo "bench_report: the dashboard did not finish drawing" >&2; exit 1; }
    echo $((page - blank))
  done > "$work/c$view"
done

a=$(median < "$work/a"); b=$(median < "$work/b"); c=$(median < "$work/c"); c1=$(median < "$work/c#campaign=1")
echo "database: $db ($(stat -c %s "$db") bytes); runs: $runs"
echo "A report generation (clearance report --all, HTML $size bytes): median ${a} ms  [$(paste -sd' ' "$work/a")]"
echo "B the same JSON from the API ($nurls requests, one client): median ${b} ms  [$(paste -sd' ' "$work/b")]"
echo "C dashboard first render (Chromium wall time minus a blank page), newest campaign: median ${c} ms  [$(paste -sd' ' "$work/c")]"
echo "C1 the same for campaign 1 (#campaign=1): median ${c1} ms  [$(paste -sd' ' "$work/c#campaign=1")]"
awk -v a="$a" -v b="$b" -v c="$c" -v c1="$c1" 'BEGIN {printf "ratios: report / API fetch = %.2f; dashboard first render / API fetch = %.2f (campaign 1: %.2f)\n", a / b, c / b, c1 / b}'
