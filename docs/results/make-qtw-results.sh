#!/usr/bin/env bash
# Regenerates docs/results/qtw.md's tables and figures (seed 002 robustness workflow, issue 16).
#
#   docs/results/make-qtw-results.sh CLEARANCE_EXE OUTDIR
#
# 1. runs docs/results/qtw-results.yaml (model qtw, one mu stage: schedules baseline, A, B, C x
#    weights WP0, WP1 at the six design points) into a temporary database;
# 2. serves it with `clearance serve` on a free 127.0.0.1 port and, per design point, renders the
#    server's own mu view (GET .../mu-view?design_point=P/S/WP0, web/report.cc MuCurvesView) of the
#    baseline and A schedules with headless Chromium into OUTDIR/img/qtw-wu-<point>.png;
# 3. writes the tables from the stage summary (GET /api/v1/campaigns/{id}) between the
#    "BEGIN generated" / "END generated" markers of OUTDIR/qtw.md (into OUTDIR/qtw-tables.md when
#    OUTDIR has no qtw.md);
#    every figure is checked against `clearance model show --json` (same code path, must agree).
# Needs: curl, python3, /usr/bin/chromium. No DDS participant is started; the server binds
# 127.0.0.1 only and is stopped on exit.
set -euo pipefail

if [[ $# -ne 2 ]]; then
  echo "usage: $0 CLEARANCE_EXE OUTDIR" >&2
  exit 2
fi
exe=$(realpath "$1")
outdir=$(realpath -m "$2")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
campaign="$here/qtw-results.yaml"
chromium=${CHROMIUM:-/usr/bin/chromium}
[[ -x "$exe" ]] || { echo "$0: $exe is not executable" >&2; exit 2; }
[[ -x "$chromium" ]] || { echo "$0: $chromium not found (set CHROMIUM)" >&2; exit 2; }

tmp=$(mktemp -d /tmp/qtw-results.XXXXXX)
server_pid=""
cleanup() {
  if [[ -n "$server_pid" ]]; then
    kill "$server_pid" 2>/dev/null || true
    # Bounded: a server still draining a connection after 5 s is killed.
    for _ in $(seq 1 50); do
      kill -0 "$server_pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  rm -rf "$tmp"
}
trap cleanup EXIT INT TERM

start=$(date +%s)
mkdir -p "$outdir/img"

# 1. The campaign (model only: a mu stage needs no rig).
"$exe" run "$campaign" --db "$tmp/qtw.db" --json >"$tmp/run.json" 2>"$tmp/run.log" || {
  cat "$tmp/run.log" >&2
  exit 1
}
cid=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["campaign_id"])' "$tmp/run.json")

# 2. The server on a free loopback port.
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$exe" serve --db "$tmp/qtw.db" --listen "127.0.0.1:$port" >"$tmp/serve.log" 2>&1 &
server_pid=$!
base="http://127.0.0.1:$port/api/v1"
for _ in $(seq 1 100); do
  curl -sf "$base/health" >/dev/null 2>&1 && break
  kill -0 "$server_pid" 2>/dev/null || { cat "$tmp/serve.log" >&2; exit 1; }
  sleep 0.1
done
curl -sf "$base/health" >/dev/null || { echo "$0: server did not come up" >&2; cat "$tmp/serve.log" >&2; exit 1; }
curl -sf "$base/campaigns/$cid" >"$tmp/campaign.json"
mid=$(python3 -c 'import json,sys; print([s["id"] for s in json.load(open(sys.argv[1]))["stages"] if s["method"] == "mu"][0])' \
  "$tmp/campaign.json")
curl -sf -o /dev/null "http://127.0.0.1:$port/style.css"

# Per design point: the server's mu views of baseline/WP0 and A/WP0 in one page with the
# dashboard's stylesheet, screenshot cropped by the window size.
points=(70 50 30 15 0 CLEAN)
for p in "${points[@]}"; do
  page="$tmp/wu-$p.html"
  {
    echo '<!doctype html><html><head><meta charset="utf-8">'
    echo "<link rel=\"stylesheet\" href=\"http://127.0.0.1:$port/style.css\">"
    echo '<style>body{margin:6px;background:#fff;width:868px}
      .row{display:flex;gap:12px} figure.group{margin:0} figure.group > figcaption{font-size:12px}
      .plot-figure:has(svg.plot.mu){display:none}
      .legend{flex-wrap:wrap;max-width:420px;gap:.2em 1em;font-size:11px}
      h1{font:600 12px system-ui,sans-serif;margin:0 0 4px}</style></head><body>'
    echo "<h1>QTW design point $p, weights WP0: l(w), fitted |W_U| and the upper edge of the fit's band (the server's mu view)</h1>"
    echo '<div class="row">'
    for s in baseline A; do
      curl -sf "$base/campaigns/$cid/methods/$mid/mu-view?design_point=$p/$s/WP0"
    done
    echo '</div>'
    echo '</body></html>'
  } >"$page"
  grep -q 'class="plot mu-weight"' "$page" || { echo "$0: no mu-weight plot for $p" >&2; exit 1; }
  png="$outdir/img/qtw-wu-$p.png"
  rm -f "$png"
  "$chromium" --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$tmp/profile" \
    --virtual-time-budget=5000 --window-size=880,380 --screenshot="$png" "file://$page" >/dev/null 2>&1
  [[ -s "$png" ]] || { echo "$0: chromium wrote no $png" >&2; exit 1; }
done

# 3. Tables from the stage summary, cross-checked against `model show --json`.
python3 - "$tmp/campaign.json" "$mid" "$outdir" "$exe" "$tmp/run.json" <<'PY'
import json, math, os, subprocess, sys

campaign = json.load(open(sys.argv[1]))
mid = int(sys.argv[2])
outdir, exe = sys.argv[3], sys.argv[4]
text_hash = json.load(open(sys.argv[5])).get("hash", "n/a")
stage = [s for s in campaign["stages"] if s["id"] == mid][0]
rows = stage["summary"]["points"]
points = ["70", "50", "30", "15", "0", "CLEAN"]
schedules = ["baseline", "A", "B", "C"]
weights = ["WP0", "WP1"]
cell = {(r["point"], r["schedule"], r["weights"]): r for r in rows}
assert len(cell) == len(points) * len(schedules) * len(weights), f"expected 48 design points, got {len(cell)}"

keys = ["j_rs", "j_np", "j_rp", "j_rp_lower", "j_rp_certified", "j_rs_exact_l", "j_rp_exact_l", "w_u_coverage"]
worst = 0.0
for (p, s, w), r in cell.items():
    shown = json.loads(subprocess.run([exe, "model", "show", "qtw", "--point", p, "--scas", s, "--weights", w, "--json"],
                                      check=True, capture_output=True, text=True).stdout)["robustness"]
    for k in keys:
        a, b = r.get(k), shown.get(k)
        if a is None or b is None:
            assert a is None and b is None, (p, s, w, k, a, b)
            continue
        worst = max(worst, abs(a - b) / max(abs(b), 1e-12))
assert worst <= 1e-9, f"campaign and model show disagree by {worst:.3g} (relative)"

def f(v, digits=3):
    return "–" if v is None or not math.isfinite(v) else f"{v:.{digits}f}"

def mark(v, digits=3):
    t = f(v, digits)
    return f"**{t}**" if v is not None and math.isfinite(v) and v >= 1.0 else t

out = []
out.append(f"<!-- generated by docs/results/make-qtw-results.sh from campaign qtw-results "
           f"(text hash {text_hash}); do not edit by hand -->")
for w in weights:
    out.append("")
    out.append(f"**Weights {w}.** Each cell: fitted W_U / exact l(w). **Bold**: ≥ 1.")
    out.append("")
    out.append("| point | " + " | ".join(f"{s} J_RS | {s} J_NP | {s} J_RP" for s in schedules) + " |")
    out.append("|---|" + "---|" * (3 * len(schedules)))
    for p in points:
        cells = []
        for s in schedules:
            r = cell[(p, s, w)]
            unstable = "" if r["nominally_stable"] else " (unstable)"
            cells += [f"{mark(r['j_rs'])} / {mark(r['j_rs_exact_l'])}{unstable}", mark(r["j_np"]),
                      f"{mark(r['j_rp'])} / {mark(r['j_rp_exact_l'])}"]
        out.append(f"| {p} | " + " | ".join(cells) + " |")
    out.append("")
    out.append(f"**Weights {w}, J_RP bounds.** Each cell: lower bound ≤ J_RP ≤ certificate over [0.01, 100] rad/s, "
               "and the J_RP peak frequency in rad/s.")
    out.append("")
    out.append("| point | " + " | ".join(schedules) + " |")
    out.append("|---|" + "---|" * len(schedules))
    for p in points:
        cells = []
        for s in schedules:
            r = cell[(p, s, w)]
            peak = "–" if r["j_rp_peak_rad_s"] is None else f"{r['j_rp_peak_rad_s']:.3g}"
            cells.append(f"{mark(r['j_rp_lower'], 4)} ≤ {mark(r['j_rp'], 4)} ≤ {mark(r['j_rp_certified'], 4)} @ {peak}")
        out.append(f"| {p} | " + " | ".join(cells) + " |")

# How close the fitted figures are to the exact-l ones, and the certificate to J_RP.
def ratio(a, b):
    return a / b if a is not None and b else float("nan")
rs = max(cell.values(), key=lambda r: ratio(r["j_rs"], r["j_rs_exact_l"]))
rp = max(cell.values(), key=lambda r: ratio(r["j_rp"], r["j_rp_exact_l"]))
ce = max(cell.values(), key=lambda r: ratio(r["j_rp_certified"], r["j_rp"]))
lo = min(cell.values(), key=lambda r: ratio(r["j_rp_lower"], r["j_rp"]))
name = lambda r: f"{r['point']}/{r['schedule']}/{r['weights']}"
out.append("")
out.append(f"Largest J_RS / J_RS(exact l): {ratio(rs['j_rs'], rs['j_rs_exact_l']):.4f} ({name(rs)}); "
           f"largest J_RP / J_RP(exact l): {ratio(rp['j_rp'], rp['j_rp_exact_l']):.4f} ({name(rp)}); "
           f"largest certificate / J_RP: {ratio(ce['j_rp_certified'], ce['j_rp']):.4f} ({name(ce)}); "
           f"smallest lower bound / J_RP: {ratio(lo['j_rp_lower'], lo['j_rp']):.4f} ({name(lo)}); "
           f"min coverage min|W_U|/l: {min(r['w_u_coverage'] for r in cell.values()):.6f}. "
           f"`model show --json` agrees with the campaign to {worst:.1e} (relative) on all 48.")

# The seed's qualitative Table 14 statements (Section VI.A), each controller with its own weights
# (Table 9: A with WP0, B and C with WP1), checked on our figures.
def over(p, s, w, k="j_rp"):
    v = cell[(p, s, w)][k]
    return v is not None and v >= 1.0
def lst(ps):
    return ", ".join(ps) if ps else "none"
claims = []
own = (("A", "WP0"), ("B", "WP1"), ("C", "WP1"))
def at(ps, s, w, k="j_rp"):
    return ", ".join(f"{p} ({f(cell[(p, s, w)][k])})" for p in ps) if ps else "none"
a_over = [p for p in points if over(p, "A", "WP0")]
a_l = [p for p in points if over(p, "A", "WP0", "j_rp_exact_l")]
claims.append(("A (WP0): J_RP < 1 at every design point except τ_w = 0",
               f"J_RP ≥ 1 at {at(a_over, 'A', 'WP0')}; with exact l at {at(a_l, 'A', 'WP0', 'j_rp_exact_l')}"))
b_over = [p for p in points if over(p, "B", "WP1")]
claims.append(("B (WP1): J_RP > 1 in most conditions, with relatively large violation",
               f"J_RP ≥ 1 at {len(b_over)} of 6: {at(b_over, 'B', 'WP1')}"))
c_over = [p for p in points if over(p, "C", "WP1")]
c_l = [p for p in points if over(p, "C", "WP1", "j_rp_exact_l")]
claims.append(("C (WP1): J_RP < 1 except τ_w = 0 and 50, with small violation",
               f"J_RP ≥ 1 at {at(c_over, 'C', 'WP1')}; with exact l at {at(c_l, 'C', 'WP1', 'j_rp_exact_l')}"))
claims.append(("Every controller at τ_w = 0: J_RS > 1 (robust stability not met)",
               "J_RS at 0: " + ", ".join(f"{s}/{w} {f(cell[('0', s, w)]['j_rs'])} (exact l {f(cell[('0', s, w)]['j_rs_exact_l'])})"
                                         for s, w in own)))
claims.append(("… the violation (J_RP) is below 1.1 and occurs at high frequency",
               "J_RP at 0: " + ", ".join(f"{s}/{w} {f(cell[('0', s, w)]['j_rp'])} at {cell[('0', s, w)]['j_rp_peak_rad_s']:.3g} rad/s"
                                         for s, w in own)
               + "; J_RS peaks at " + ", ".join(f"{cell[('0', s, w)]['j_rs_peak_rad_s']:.3g}" for s, w in own) + " rad/s"))
out.append("")
out.append("**The seed's Table 14 findings (Section VI.A), each controller with its own weights (seed Table 9), checked on these figures** (fitted W_U unless said):")
out.append("")
out.append("| seed 002 | ClearRig |")
out.append("|---|---|")
for c, ours in claims:
    out.append(f"| {c} | {ours} |")
text = "\n".join(out) + "\n"

doc = os.path.join(outdir, "qtw.md")
if not os.path.exists(doc):
    open(os.path.join(outdir, "qtw-tables.md"), "w").write(text)
else:
    d = open(doc).read()
    b, e = "<!-- BEGIN generated: qtw tables -->", "<!-- END generated: qtw tables -->"
    i, j = d.find(b), d.find(e)
    if i < 0 or j < i:
        sys.exit(f"{doc}: markers '{b}' / '{e}' not found")
    d = d[: i + len(b)] + "\n" + text + d[j:]
    open(doc + ".tmp", "w").write(d)
    os.replace(doc + ".tmp", doc)
PY

for p in "${points[@]}"; do
  size=$(stat -c %s "$outdir/img/qtw-wu-$p.png")
  echo "img/qtw-wu-$p.png: $size bytes"
done
echo "done in $(( $(date +%s) - start )) s: tables in $outdir/$([[ -f "$outdir/qtw-tables.md" ]] && echo qtw-tables.md || echo qtw.md), figures in $outdir/img/"
