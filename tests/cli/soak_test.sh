#!/usr/bin/env bash
# SIGKILL soak (issue 26, item 5), bounded in count and time:
#   1. `clearance run` of two campaigns that hold every method (nominal, grid, polynomial,
#      probabilistic, mu, hil on the in-process rig), each killed with SIGKILL at random moments
#      and continued with --resume until it completes: the file passes SQLite's integrity check
#      after every kill, every point is stored once, and `clearance compare` against an
#      uninterrupted run of the same text finds no difference;
#   2. `clearance serve` under HTTP load (wrk), killed with SIGKILL mid-load: the database file
#      is byte for byte what it was (a reader never writes), and a new server answers as before.
#   tests/cli/soak_test.sh CLEARANCE WORK_DIR [KILLS_PER_CAMPAIGN (4)] [SEED ($$)]
# The CI entry runs 4 kills per campaign and 3 serve kills; the long soak (docs/ci.md):
#   tests/cli/soak_test.sh build/clearance/cli/clearance /tmp/soak 50
set -euo pipefail
CLEARANCE="$1"; WORK="$2"; KILLS="${3:-4}"; SEED="${4:-$$}"
RANDOM="$SEED"
fail() { echo "FAIL: $* (seed $SEED)" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "SKIPPED: sqlite3 is not installed"; exit 77; }
rm -rf "$WORK"; mkdir -p "$WORK"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
t0=$(date +%s)
say() { echo "[soak $(( $(date +%s) - t0 ))s] $*"; }
now_ms() { date +%s%3N; }

cat > "$WORK/mh1000.yaml" <<'EOF'
campaign: soak-mh1000
seed: 11
model: {builtin: mh1000}
scas: K4
parameters: all
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - name: s_rgs
    type: modal
    short_period: {wn: [4, 6], zeta: [0.5, 0.9]}
    phugoid: {wn: [1, 1.5], zeta: [0.1, 0.3]}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [flight_speed_mps, mass_kg], points: 150, batch: 64}
  - name: map
    method: polynomial
    axes: [flight_speed_mps, mass_kg]
    region: [{half_plane: {sigma: 0.2}}, {sector: {zeta_min: 0.1}}]
  - name: monte-carlo
    method: probabilistic
    samples: 20001
    degradation:
      parameters: [flight_speed_mps, mass_kg]
      rho: [0.5, 1.5]
  - {name: mu, method: mu, study: parametric, parameters: [C_Zq, C_mq], frequencies: 20}
EOF
cat > "$WORK/qtw.yaml" <<'EOF'
campaign: soak-qtw
seed: 7
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.1, 3.0], nominal: 1.0}
criteria:
  - {name: damped, type: d_region, region: [{half_plane: {sigma: 0.02}}, {sector: {zeta_min: 0.2}}]}
  - {name: pitch_step, type: step_response, amplitude_rad: 0.05, duration_s: 30, dt_s: 0.05, overshoot_pct: 60, settling_time_s: 25}
stages:
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 80, batch: 16}
  - {name: robustness, method: mu, study: qtw_robustness, weights: [WP0], frequencies: 20}
  - {name: hil, method: hil, points: worst, from: grid, count: 10}
  - {name: random, method: probabilistic, samples: 4000}
rig:
  mode: inprocess
EOF

# Rows per stage, in stage order: what "every point once" is checked against.
rows() {
  sqlite3 "$1" "SELECT s.idx, s.name,
    (SELECT coalesce(sum(n), 0) FROM sample_chunks WHERE stage_id = s.id),
    (SELECT count(*) FROM boxes WHERE stage_id = s.id),
    (SELECT count(*) FROM hil_runs WHERE stage_id = s.id),
    (SELECT count(*) FROM mu_points WHERE stage_id = s.id),
    (SELECT count(*) FROM probabilities WHERE stage_id = s.id), s.status, s.evaluations, s.summary
    FROM stages s ORDER BY s.idx" 2>/dev/null
}
integrity() { [ "$(sqlite3 "$1" "PRAGMA integrity_check" 2>&1)" = ok ]; }

# 1. run: random SIGKILLs, --resume until done, compared with an uninterrupted run
sleep_ms() { sleep "$(printf '%d.%03d' $(( $1 / 1000 )) $(( $1 % 1000 )))"; }
# Runs campaign $1 into database $2 (--resume when it exists), killing each attempt after a
# random delay in [20, 20 + $3) ms while fewer than $4 kills landed, until an attempt
# completes. Checks the file's integrity after every attempt. Sets LANDED to the kills that landed.
soak_chain() {
  local c="$1" db="$2" window="$3" want="$4" killed=0 attempts=0 rc pid delay
  while :; do
    attempts=$(( attempts + 1 ))
    [ "$attempts" -le $(( want * 3 + 5 )) ] || fail "$c: not complete after $attempts attempts"
    local resume=(); [ ! -e "$db" ] || resume=(--resume)
    "$CLEARANCE" run "$WORK/$c.yaml" --db "$db" --quiet --jobs 2 "${resume[@]}" >> "$WORK/$c-soak.log" 2>&1 & pid=$!; PIDS+=("$pid")
    if [ "$killed" -lt "$want" ]; then
      delay=$(( RANDOM % window + 20 ))
      sleep_ms "$delay"
      kill -KILL "$pid" 2>/dev/null || true
    fi
    rc=0; wait "$pid" 2>/dev/null || rc=$?
    [ "$rc" != 137 ] || killed=$(( killed + 1 ))  # a kill that came after the end does not count
    if [ -e "$db" ]; then integrity "$db" || fail "$c: integrity check failed after attempt $attempts (rc $rc)"; fi
    [ "$rc" = 0 ] && break
    [ "$rc" = 137 ] || { tail "$WORK/$c-soak.log"; fail "$c: run exited $rc"; }
  done
  LANDED="$killed"
}
# The resumed database $2 against the uninterrupted $1: the same rows and verdicts, each point once.
same_as_ref() {
  local c="$1" ref="$2" db="$3"
  [ "$(rows "$ref")" = "$(rows "$db")" ] || { rows "$ref"; echo ---; rows "$db"; fail "$c: rows per stage differ from the uninterrupted run"; }
  [ "$(sqlite3 "$db" "SELECT count(*) FROM campaigns")" = 1 ] || fail "$c: --resume started a second campaign"
  [ "$(sqlite3 "$db" "SELECT status FROM campaigns")" = completed ] || fail "$c: the campaign is not completed"
  local dups overlaps
  dups="$(sqlite3 "$db" "SELECT count(*) FROM (SELECT stage_id, point_index FROM hil_runs GROUP BY 1, 2 HAVING count(*) > 1)")"
  [ "$dups" = 0 ] || fail "$c: $dups hil points stored twice"
  overlaps="$(sqlite3 "$db" "SELECT count(*) FROM sample_chunks a JOIN sample_chunks b ON a.stage_id = b.stage_id AND a.id < b.id
    AND a.first_idx < b.first_idx + b.n AND b.first_idx < a.first_idx + a.n")"
  [ "$overlaps" = 0 ] || fail "$c: $overlaps sample chunks overlap (points stored twice)"
  "$CLEARANCE" compare "$ref" "$db" --fail-on-regression --json > "$WORK/$c-compare.json" 2> "$WORK/$c-compare.err" ||
    { cat "$WORK/$c-compare.err"; fail "$c: clearance compare"; }
  grep -q '"regressions": \[\]' "$WORK/$c-compare.json" && grep -q '"improvements": \[\]' "$WORK/$c-compare.json" ||
    { head -40 "$WORK/$c-compare.json"; fail "$c: the resumed run differs from the uninterrupted one"; }
}

for c in mh1000 qtw; do
  ref="$WORK/$c-ref.db"
  start=$(now_ms)
  "$CLEARANCE" run "$WORK/$c.yaml" --db "$ref" --quiet --jobs 2 > "$WORK/$c-ref.log" 2>&1 || { tail "$WORK/$c-ref.log"; fail "$c: the uninterrupted run"; }
  span=$(( $(now_ms) - start ))
  [ "$span" -ge 200 ] || fail "$c: the uninterrupted run took $span ms, too short to kill inside"
  # KILLS single kills at moments spread over a whole run (start-up, every stage, the end),
  # each resumed to completion on a fresh file ...
  landed=0
  for k in $(seq 1 "$KILLS"); do
    db="$WORK/$c-soak$k.db"
    soak_chain "$c" "$db" "$span" 1
    landed=$(( landed + LANDED ))
    same_as_ref "$c" "$ref" "$db"
  done
  # ... and one chain of kills, each early in its attempt, resumed after each.
  db="$WORK/$c-chain.db"
  soak_chain "$c" "$db" $(( span / 3 + 1 )) "$KILLS"
  chain="$LANDED"
  same_as_ref "$c" "$ref" "$db"
  say "run $c (whole run $span ms): $landed of $KILLS single kills landed mid-run, a chain of $chain kills; integrity ok after each, rows and verdicts as the uninterrupted run"
done

# 2. serve under load, SIGKILLed
command -v wrk >/dev/null || { echo "SKIPPED (serve part): wrk is not installed"; exit 0; }
db="$WORK/mh1000-ref.db"
sqlite3 "$db" "PRAGMA wal_checkpoint(TRUNCATE)" > /dev/null
sum="$(sha256sum < "$db")"
port_of() {  # the port a server wrote to its log, or fail
  for _ in $(seq 1 100); do
    p="$(grep -o 'serving http://127.0.0.1:[0-9]*' "$1" | grep -o '[0-9]*$' | head -1 || true)"
    [ -z "$p" ] || { echo "$p"; return; }
    sleep 0.1
  done
  cat "$1" >&2; fail "the server did not say its port"
}
"$CLEARANCE" serve --db "$db" --listen 127.0.0.1:0 > "$WORK/serve0.log" 2>&1 & pid=$!; PIDS+=("$pid")
port="$(port_of "$WORK/serve0.log")"
curl -fsS "http://127.0.0.1:$port/api/v1/campaigns" > "$WORK/before.json" || fail "the first server does not answer"
kill -TERM "$pid"; wait "$pid" 2>/dev/null || true
stage="$(sqlite3 "$db" "SELECT id FROM stages WHERE name = 'grid'")"
for k in 1 2 3; do
  : > "$WORK/serve$k.log"
  "$CLEARANCE" serve --db "$db" --listen 127.0.0.1:0 > "$WORK/serve$k.log" 2>&1 & pid=$!; PIDS+=("$pid")
  port="$(port_of "$WORK/serve$k.log")"
  wrk -t 2 -c 8 -d 3s "http://127.0.0.1:$port/api/v1/campaigns/1/methods/$stage/map?x=flight_speed_mps&y=mass_kg" > "$WORK/wrk$k.log" 2>&1 & load=$!; PIDS+=("$load")
  sleep "1.$(( RANDOM % 900 + 100 ))"
  kill -KILL "$pid"; wait "$pid" 2>/dev/null || true
  wait "$load" 2>/dev/null || true
  served="$(grep -o '[0-9]* requests in' "$WORK/wrk$k.log" | grep -o '^[0-9]*' || echo 0)"
  [ "${served:-0}" -gt 0 ] || { cat "$WORK/wrk$k.log"; fail "serve $k: no request answered before the kill"; }
  [ "$(sha256sum < "$db")" = "$sum" ] || fail "serve $k: the database changed under a killed reader"
  integrity "$db" || fail "serve $k: integrity check failed"
  say "serve $k: SIGKILL after $served requests under load; the file unchanged"
done
"$CLEARANCE" serve --db "$db" --listen 127.0.0.1:0 > "$WORK/serve-after.log" 2>&1 & pid=$!; PIDS+=("$pid")
port="$(port_of "$WORK/serve-after.log")"
curl -fsS "http://127.0.0.1:$port/api/v1/campaigns" > "$WORK/after.json" || fail "a new server does not answer"
kill -TERM "$pid"; wait "$pid" 2>/dev/null || true
cmp -s "$WORK/before.json" "$WORK/after.json" || fail "the campaign list changed across the killed servers"
say "PASS (seed $SEED)"
