#!/usr/bin/env bash
# The SCAS conformance kit against real SCAS processes (issue 21, docs/conformance.md):
#   1. `clearance conformance --scas reference`: rig-scas (Fast DDS) conforms, exit 0, JUnit
#      with every case and no failure;
#   2. the C SCAS on Cyclone DDS (tests/interop/cyclone_scas, written from the ICD alone)
#      conforms, bit-identical to the reference (tolerance 0);
#      on a plant the test started (--plant attached); then SIGKILL of that SCAS and a new one
#      on the same, still running plant conforms again (ICD rule T5: a UDP SCAS may restart alone);
#   3. each deliberately broken variant of it does not (exit 1), and the first rule the kit
#      names is the one the variant breaks: no-antiwindup L7, integrator-after-update L6,
#      ignore-valid-mask L8, wrong-sign L3;
#      and a flight computer with its own gain table (variant own-tables, k_p 0.2 % high) fails
#      bit-identity with L3 but conforms within --tolerance 0.5 --trace-tolerance 0.05 (ICD L10);
#   4. bad input: an unknown option value and a campaign without a hil stage exit 2 naming it;
#   5. the cases the kit's rig cannot produce, by a Cyclone stand-in driver and plant
#      (cyclone_scas/scas_probe.c) against rig-scas and cyclone-scas: a refused configuration
#      (M3), a pilot command that never comes (A2, fault 5), CMD_ABORT from FAULT (M6), frames
#      of another run (A1), a run to "done" (M5), CMD_SHUTDOWN (M8).
#   tests/interop/conformance_test.sh CLEARANCE CYCLONE_SCAS("" when not built) SOURCE_DIR WORK_DIR
set -euo pipefail
CLEARANCE="$1"; CYCLONE="$2"; SRC="$3"; WORK="$4"
fail() { echo "FAIL: $*" >&2; exit 1; }
export FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/dds/profiles.xml"
export CYCLONEDDS_URI="${CLEARRIG_TEST_CYCLONE_URI:-file://$SRC/tests/interop/cyclone_scas/cyclonedds-loopback.xml}"
unset CLEARRIG_SECURITY_DIR
rm -rf "$WORK"; mkdir -p "$WORK"
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done; sleep 0.3; for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
t0=$(date +%s)
say() { echo "[interop $(( $(date +%s) - t0 ))s] $*"; }

# A DDS domain of our own, leased like rig::DomainLease (flock on the same lock files), so that
# no concurrent test's rig shares it.
DOMAIN=""
for d in $(seq 20 219 | shuf); do
  exec {lockfd}>"/tmp/clearrig-dds-domain-$d.lock"
  if flock -n "$lockfd"; then DOMAIN=$d; break; fi
  exec {lockfd}>&-
done
[ -n "$DOMAIN" ] || fail "no free DDS domain in 20..219"
say "domain $DOMAIN"

# 1. the reference SCAS
set +e
"$CLEARANCE" --log-level warn conformance --domain "$DOMAIN" --scas reference --junit "$WORK/reference.xml" >"$WORK/reference.txt" 2>"$WORK/reference.err"
rc=$?
set -e
cat "$WORK/reference.txt"
[ $rc -eq 0 ] || fail "rig-scas does not conform (exit $rc): $(tail -5 "$WORK/reference.err")"
grep -q "^CONFORMS: 12 of 12 cases passed" "$WORK/reference.txt" || fail "rig-scas: not 12 of 12 cases"
cases=$(grep -c "<testcase " "$WORK/reference.xml")
[ "$cases" -eq 12 ] || fail "JUnit: $cases testcases, 12 expected"
! grep -q "<failure" "$WORK/reference.xml" || fail "JUnit of a conforming SCAS holds a failure"
say "rig-scas conforms"

# 4. bad input (before the Cyclone part, which may be skipped)
set +e
"$CLEARANCE" conformance --plant nowhere >/dev/null 2>"$WORK/bad1.err"; rc1=$?
printf 'campaign: x\nmodel: {builtin: qtw}\nscas: A\nparameters:\n  - {name: tilt_deg, range: [0, 90], nominal: 15}\ncriteria:\n  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}\nstages:\n  - {name: g, method: nominal}\n' >"$WORK/nohil.yaml"
"$CLEARANCE" conformance --campaign "$WORK/nohil.yaml" --domain "$DOMAIN" --scas reference >/dev/null 2>"$WORK/bad2.err"; rc2=$?
set -e
[ $rc1 -eq 2 ] && grep -q -- "--plant" "$WORK/bad1.err" || fail "--plant nowhere: exit $rc1, $(cat "$WORK/bad1.err")"
[ $rc2 -eq 2 ] && grep -q "nohil.yaml" "$WORK/bad2.err" && grep -q "hil stage" "$WORK/bad2.err" || fail "no hil stage: exit $rc2, $(cat "$WORK/bad2.err")"
say "bad input: exit 2, named"

if [ -z "$CYCLONE" ] || [ ! -x "$CYCLONE" ]; then
  echo "SKIPPED: the Cyclone DDS SCAS is not built (cyclonedds-dev not installed); rig-scas part passed"
  exit 77
fi

# Runs the kit (extra options $3...) against the Cyclone SCAS variant $1; output in $WORK/$2.txt,
# exit code in KIT_RC; with KEEP_SCAS=1 the SCAS is left running (its pid in SCAS_PID).
kit() {
  local v=$1 out=$2
  shift 2
  "$CYCLONE" --domain "$DOMAIN" --variant "$v" 2>"$WORK/$out.scas.err" &
  SCAS_PID=$!
  PIDS+=("$SCAS_PID")
  set +e
  "$CLEARANCE" --log-level warn conformance --domain "$DOMAIN" --junit "$WORK/$out.xml" "$@" >"$WORK/$out.txt" 2>"$WORK/$out.err"
  KIT_RC=$?
  set -e
  [ "${KEEP_SCAS:-0}" = 1 ] && return 0
  kill -TERM "$SCAS_PID" 2>/dev/null || true
  wait "$SCAS_PID" 2>/dev/null || true
}

# 2. the Cyclone SCAS
mkdir -p "$WORK/cyclone"; WORK="$WORK/cyclone"
"$(dirname "$CLEARANCE")/../../rig/rig-plant" --domain "$DOMAIN" 2>"$WORK/plant.err" &
PLANT_PID=$!
PIDS+=("$PLANT_PID")
KEEP_SCAS=1 kit reference reference --plant attached; rc=$KIT_RC
cat "$WORK/reference.txt"
[ "$rc" -eq 0 ] || fail "cyclone-scas does not conform (exit $rc): $(grep -A3 FAIL "$WORK/reference.txt" | head -20)"
grep -q "of 'cyclone-scas'" "$WORK/reference.txt" || fail "the kit did not fly cyclone-scas"
say "cyclone-scas conforms (bit-identical), on the test's plant"
kill -KILL "$SCAS_PID"; wait "$SCAS_PID" 2>/dev/null || true
kit reference restarted --plant attached; rc=$KIT_RC
[ "$rc" -eq 0 ] || fail "a new cyclone-scas after SIGKILL, same plant: exit $rc: $(grep -A3 FAIL "$WORK/restarted.txt" | head -20)"
kill -0 "$PLANT_PID" || fail "the plant did not survive"
kill -TERM "$PLANT_PID"; wait "$PLANT_PID" 2>/dev/null || true
say "after SIGKILL of the SCAS alone, a new one on the same plant conforms (T5)"

# 3. the broken variants, each caught by its rule
for vr in no-antiwindup:L7 integrator-after-update:L6 ignore-valid-mask:L8 wrong-sign:L3; do
  v=${vr%%:*}; want=${vr##*:}
  kit "$v" "$v"; rc=$KIT_RC
  [ "$rc" -eq 1 ] || fail "$v: exit $rc, 1 expected: $(tail -3 "$WORK/$v.txt")"
  first=$(sed -n 's/.*; first: rule \([A-Z][0-9]*\).*/\1/p' "$WORK/$v.txt")
  [ "$first" = "$want" ] || fail "$v: first broken rule '$first', $want expected: $(grep -A4 FAIL "$WORK/$v.txt" | head -12)"
  grep -q "rules broken: .*$want" "$WORK/$v.xml" || fail "$v: JUnit does not name rule $want"
  say "$v: fails, first broken rule $want ($(tail -1 "$WORK/$v.txt" | sed 's/.*; first: //'))"
done
# Own tables (L10): not bit-identical, conforming within stated tolerances.
kit own-tables own-tables; rc=$KIT_RC
first=$(sed -n 's/.*; first: rule \([A-Z][0-9]*\).*/\1/p' "$WORK/own-tables.txt")
[ "$rc" -eq 1 ] && [ "$first" = L3 ] || fail "own-tables at tolerance 0: exit $rc, first rule '$first' (1, L3 expected)"
kit own-tables own-tables-tol --tolerance 0.5 --trace-tolerance 0.05; rc=$KIT_RC
[ "$rc" -eq 0 ] || fail "own-tables within --tolerance 0.5 --trace-tolerance 0.05: exit $rc: $(grep -A3 FAIL "$WORK/own-tables-tol.txt" | head -12)"
say "own-tables: L3 at tolerance 0, conforms within --tolerance 0.5 --trace-tolerance 0.05"

# 5. the probe
PROBE="$(dirname "$CYCLONE")/cyclone-scas-probe"
CONFIG="${CYCLONEDDS_URI#file://}"
for scas in "$(dirname "$CLEARANCE")/../../rig/rig-scas" "$CYCLONE"; do
  name=$(basename "$scas")
  "$scas" --domain "$DOMAIN" 2>"$WORK/probe-$name.scas.err" &
  pid=$!
  PIDS+=("$pid")
  set +e
  "$PROBE" --domain "$DOMAIN" --config "$CONFIG" >"$WORK/probe-$name.txt" 2>&1
  rc=$?
  set -e
  for _ in $(seq 1 30); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  alive=0; kill -0 "$pid" 2>/dev/null && alive=1
  kill -KILL "$pid" 2>/dev/null || true; wait "$pid" 2>/dev/null || true
  [ $rc -eq 0 ] || fail "probe against $name: exit $rc: $(grep FAIL "$WORK/probe-$name.txt")"
  [ $alive -eq 0 ] || fail "$name still running 3 s after CMD_SHUTDOWN (M8)"
  say "probe against $name: $(grep -c '^ok' "$WORK/probe-$name.txt") checks passed, exited on CMD_SHUTDOWN"
done
say "done"
