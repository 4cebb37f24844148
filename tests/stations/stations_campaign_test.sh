#!/usr/bin/env bash
# Several rig stations in one campaign (issue 19, docs/hil.md "Several rig stations"), real
# rig-plant + rig-scas over Fast DDS on loopback, each station on a DDS domain of its own:
#   1. the demo's hil stages (deploy/campaigns/qtw-demo.yaml) on three local stations store
#      verdicts and margins bit-identical to one station, every point once, named by station,
#      and `clearance compare` finds no difference;
#   2. one station's rig-scas killed (SIGKILL) mid-campaign: its point is flown again on another
#      station, 0 points lost, 0 stored twice, none a rig fault, the verdicts those of one station;
#   3. a station attached late (its nodes started after the campaign) joins the queue and flies
#      points;
#   4. SIGKILL of the runner mid-stage, then --resume: every point stored once, verdicts as one
#      station's;
#   5. every station down: after stations_down_timeout_s the points are stored as rig faults and
#      the run exits 1 naming the station;
#   6. bad `stations:` entries (duplicate domain, duplicate name, unknown key, the section's own
#      domain beside stations, --domain) exit 2 naming file and line, and create nothing.
#   tests/stations/stations_campaign_test.sh CLEARANCE RIG_PLANT RIG_SCAS SOURCE_DIR WORK_DIR
set -euo pipefail
CLEARANCE="$1"; PLANT="$2"; SCAS="$3"; SRC="$4"; WORK="$5"
fail() { echo "FAIL: $*" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "SKIPPED: sqlite3 is not installed"; exit 77; }
export FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/dds/profiles.xml"
unset CLEARRIG_SECURITY_DIR
rm -rf "$WORK"; mkdir -p "$WORK"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
t0=$(date +%s)
say() { echo "[stations $(( $(date +%s) - t0 ))s] $*"; }
# Stored verdicts, bit for bit (margins as %.17g), in point order; the station left out.
verdicts() { sqlite3 "$1" "SELECT s.name, r.point_index, r.verdict, printf('%.17g', r.margin), r.model_pass, printf('%.17g', r.model_margin), hex(r.verdicts) FROM hil_runs r JOIN stages s ON s.id = r.stage_id ORDER BY s.name, r.point_index"; }
# The campaign of stations.yaml.in with N points and the given stations block appended to rig:.
campaign() {  # $1 out file, $2 points, $3 stations block ("" = one station)
  sed -e "s/POINTS/$2/" "$SRC/tests/stations/stations.yaml.in" > "$1"
  [ -z "$3" ] || printf '%s\n' "$3" >> "$1"
}
THREE='  stations:
    - {name: bench-a}
    - {name: bench-b}
    - {name: bench-c}'

# 1. the demo's hil stages, one station and three
say "case 1: the demo's hil stages on one station and on three"
cp "$SRC/deploy/campaigns/qtw-demo.yaml" "$WORK/demo1.yaml"
{ cat "$SRC/deploy/campaigns/qtw-demo.yaml"; printf '%s\n' "$THREE"; } > "$WORK/demo3.yaml"
"$CLEARANCE" run "$WORK/demo1.yaml" --db "$WORK/demo1.db" --quiet -j 2 > "$WORK/demo1.log" 2>&1 || { tail "$WORK/demo1.log"; fail "demo on one station"; }
"$CLEARANCE" run "$WORK/demo3.yaml" --db "$WORK/demo3.db" --quiet -j 2 > "$WORK/demo3.log" 2>&1 || { tail "$WORK/demo3.log"; fail "demo on three stations"; }
verdicts "$WORK/demo1.db" > "$WORK/demo1.txt"
verdicts "$WORK/demo3.db" > "$WORK/demo3.txt"
n="$(wc -l < "$WORK/demo1.txt")"
[ "$n" -ge 6 ] || fail "the demo stored $n hil points, expected its 6"
diff "$WORK/demo1.txt" "$WORK/demo3.txt" || fail "three stations stored other verdicts than one"
[ "$(sqlite3 "$WORK/demo1.db" "SELECT DISTINCT station FROM hil_runs")" = rig ] || fail "the single station is not named 'rig'"
used="$(sqlite3 "$WORK/demo3.db" "SELECT count(DISTINCT station) FROM hil_runs WHERE station IN ('bench-a','bench-b','bench-c')")"
all="$(sqlite3 "$WORK/demo3.db" "SELECT count(*) FROM hil_runs WHERE station IN ('bench-a','bench-b','bench-c')")"
[ "$all" = "$n" ] || fail "$all of $n points name one of the three stations"
[ "$used" -ge 2 ] || fail "only $used of the three stations flew points"
doms="$(grep -o 'on DDS domain [0-9]*' "$WORK/demo3.log" | sort -u | wc -l)"
[ "$doms" -ge 3 ] || { grep "DDS domain" "$WORK/demo3.log"; fail "the three stations did not use three domains ($doms)"; }
"$CLEARANCE" compare "$WORK/demo1.db" "$WORK/demo3.db" --fail-on-regression --json > "$WORK/compare.json" 2> "$WORK/compare.err" ||
  { cat "$WORK/compare.err"; fail "clearance compare of one vs three stations"; }
grep -q '"regressions": \[\]' "$WORK/compare.json" && grep -q '"improvements": \[\]' "$WORK/compare.json" ||
  { head -40 "$WORK/compare.json"; fail "clearance compare sees the station as a difference"; }
say "case 1: $n points bit-identical on three stations ($used flew points, $doms domains); compare: no difference"
sqlite3 "$WORK/demo3.db" "SELECT station, count(*) FROM hil_runs GROUP BY station"

# The reference of cases 2 and 4: nine random points on one station.
campaign "$WORK/one.yaml" 9 ""
"$CLEARANCE" run "$WORK/one.yaml" --db "$WORK/one.db" --quiet > "$WORK/one.log" 2>&1 || { tail "$WORK/one.log"; fail "9 points on one station"; }
verdicts "$WORK/one.db" > "$WORK/one.txt"
[ "$(wc -l < "$WORK/one.txt")" = 9 ] || fail "one station stored $(wc -l < "$WORK/one.txt") of 9 points"
grep -q rig_fault "$WORK/one.txt" && fail "the reference run has a rig fault"

# 2. a station's SCAS killed mid-campaign
say "case 2: one station's rig-scas killed mid-campaign"
campaign "$WORK/kill.yaml" 9 "$THREE"
"$CLEARANCE" run "$WORK/kill.yaml" --db "$WORK/kill.db" --quiet > "$WORK/kill.log" 2>&1 & RUN=$!; PIDS+=($RUN)
victim=""
for _ in $(seq 1 300); do  # until two points are stored (bounded, 60 s): the stage is flying
  stored="$(sqlite3 "$WORK/kill.db" "SELECT count(*) FROM hil_runs" 2>/dev/null || echo 0)"
  if [ "${stored:-0}" -ge 2 ]; then
    victim="$(pgrep -P "$RUN" -x rig-scas | head -1 || true)"
    break
  fi
  sleep 0.2
done
[ -n "$victim" ] || fail "no rig-scas of the running campaign to kill"
kill -KILL "$victim"
rc=0; wait "$RUN" || rc=$?
[ "$rc" = 0 ] || { tail -20 "$WORK/kill.log"; fail "the campaign with a killed SCAS exited $rc"; }
verdicts "$WORK/kill.db" > "$WORK/kill.txt"
diff "$WORK/one.txt" "$WORK/kill.txt" || fail "after the kill the stored verdicts differ from one station's (lost, doubled or faulted points)"
[ "$(sqlite3 "$WORK/kill.db" "SELECT count(DISTINCT point_index) FROM hil_runs")" = 9 ] || fail "points lost or stored twice"
grep -q "rig fault on station 'bench-[abc]'.*flown again, on another station" "$WORK/kill.log" || { tail -30 "$WORK/kill.log"; fail "the log does not say the point was flown again on another station"; }
retried_on="$(sqlite3 "$WORK/kill.db" "SELECT json_extract(summary, '\$.stations') FROM stages WHERE name = 'hil_random'")"
say "case 2: SCAS $victim killed; 9 of 9 points stored once, verdicts equal one station's; stations $retried_on"

# 3. a station attached late
say "case 3: a station whose nodes start after the campaign"
LATE=$(( $$ % 60 + 160 ))
campaign "$WORK/late.yaml" 8 "  node_timeout_s: 3
  stations:
    - {name: local-a}
    - {name: late, mode: attach, domain: $LATE}"
"$CLEARANCE" run "$WORK/late.yaml" --db "$WORK/late.db" --quiet > "$WORK/late.log" 2>&1 & RUN=$!; PIDS+=($RUN)
for _ in $(seq 1 150); do grep -q "the station joins when they are" "$WORK/late.log" && break; sleep 0.2; done
grep -q "the station joins when they are" "$WORK/late.log" || { cat "$WORK/late.log"; fail "the late station was not reported down at the start"; }
"$PLANT" --domain "$LATE" --idle-exit-s 60 > "$WORK/late-plant.log" 2>&1 & PIDS+=($!)
"$SCAS" --domain "$LATE" --idle-exit-s 60 > "$WORK/late-scas.log" 2>&1 & PIDS+=($!)
rc=0; wait "$RUN" || rc=$?
[ "$rc" = 0 ] || { tail -20 "$WORK/late.log"; fail "the campaign with a late station exited $rc"; }
late_points="$(sqlite3 "$WORK/late.db" "SELECT count(*) FROM hil_runs WHERE station = 'late'")"
[ "$late_points" -ge 1 ] || { sqlite3 "$WORK/late.db" "SELECT point_index, station FROM hil_runs"; fail "the late station flew no point"; }
[ "$(sqlite3 "$WORK/late.db" "SELECT count(*) FROM hil_runs WHERE verdict != 'rig_fault'")" = 8 ] || fail "8 points not all flown"
say "case 3: the late station flew $late_points of 8 points"

# 4. SIGKILL of the runner mid-stage, then --resume
say "case 4: the runner killed mid-stage, then --resume"
campaign "$WORK/resume.yaml" 9 "  stations:
    - {name: bench-a}
    - {name: bench-b}"
"$CLEARANCE" run "$WORK/resume.yaml" --db "$WORK/resume.db" --quiet > "$WORK/resume1.log" 2>&1 & RUN=$!; PIDS+=($RUN)
killed=0
for _ in $(seq 1 300); do
  stored="$(sqlite3 "$WORK/resume.db" "SELECT count(*) FROM hil_runs" 2>/dev/null || echo 0)"
  if [ "${stored:-0}" -ge 2 ]; then kill -KILL "$RUN"; killed=1; break; fi
  sleep 0.2
done
wait "$RUN" 2>/dev/null || true
[ "$killed" = 1 ] || fail "the runner stored fewer than 2 points in 60 s"
before="$(sqlite3 "$WORK/resume.db" "SELECT count(*) FROM hil_runs")"
[ "$before" -lt 9 ] || fail "the runner had finished before the kill"
"$CLEARANCE" run "$WORK/resume.yaml" --db "$WORK/resume.db" --quiet --resume > "$WORK/resume2.log" 2>&1 || { tail "$WORK/resume2.log"; fail "--resume"; }
verdicts "$WORK/resume.db" > "$WORK/resume.txt"
diff "$WORK/one.txt" "$WORK/resume.txt" || fail "after the kill and --resume the verdicts differ from one station's"
say "case 4: killed with $before of 9 stored; --resume stored the rest, each point once"

# 5. every station down
say "case 5: every station down"
DOWN=$(( $$ % 60 + 100 ))
campaign "$WORK/down.yaml" 3 "  node_timeout_s: 2
  stations_down_timeout_s: 3
  stations:
    - {name: dark, mode: attach, domain: $DOWN}"
rc=0; "$CLEARANCE" run "$WORK/down.yaml" --db "$WORK/down.db" --quiet > "$WORK/down.log" 2>&1 || rc=$?
[ "$rc" = 1 ] || { cat "$WORK/down.log"; fail "every station down exited $rc, expected 1"; }
grep -q "no rig station up for 3 s (dark: its nodes have not come up)" "$WORK/down.log" || { cat "$WORK/down.log"; fail "the message does not name the station"; }
[ "$(sqlite3 "$WORK/down.db" "SELECT count(*) FROM hil_runs WHERE verdict = 'rig_fault'")" = 3 ] || fail "the 3 points are not stored as rig faults"
say "case 5: exit 1 naming the station, 3 points stored as rig faults"

# 6. bad stations entries
say "case 6: bad stations entries"
bad() {  # $1 name, $2 stations block, $3 expected message (grep -E), [$4 extra args]
  campaign "$WORK/bad-$1.yaml" 3 "$2"
  rc=0; "$CLEARANCE" run "$WORK/bad-$1.yaml" --db "$WORK/bad-$1.db" --quiet ${4:-} > "$WORK/bad-$1.log" 2>&1 || rc=$?
  [ "$rc" = 2 ] || { cat "$WORK/bad-$1.log"; fail "$1: exit $rc, expected 2"; }
  grep -Eq "bad-$1.yaml:[0-9]+:[0-9]+: .*$3" "$WORK/bad-$1.log" || { cat "$WORK/bad-$1.log"; fail "$1: no located error '$3'"; }
  [ ! -e "$WORK/bad-$1.db" ] || fail "$1: the refused run created its database"
}
bad dupdomain '  stations:
    - {name: a, domain: 41}
    - {name: b, domain: 41}' "rig.stations\[1\].domain: DDS domain 41 is another station's"
bad dupname '  stations:
    - {name: a}
    - {name: a}' "rig.stations\[1\].name: station 'a' is named twice"
bad unknown '  stations:
    - {name: a, domian: 41}' "unknown key 'domian'"
bad sectiondomain '  domain: 40
  stations:
    - {name: a}' "rig.domain: with 'stations' every station names its own domain"
campaign "$WORK/bad-flag.yaml" 3 "$THREE"
rc=0; "$CLEARANCE" run "$WORK/bad-flag.yaml" --db "$WORK/bad-flag.db" --quiet --domain 44 > "$WORK/bad-flag.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q -- "--domain: the campaign's rig has stations" "$WORK/bad-flag.log" || { cat "$WORK/bad-flag.log"; fail "--domain with stations: exit $rc"; }
[ ! -e "$WORK/bad-flag.db" ] || fail "--domain with stations created its database"
say "case 6: duplicate domain, duplicate name, unknown key, section domain, --domain: exit 2, located, nothing created"
say "PASS"
