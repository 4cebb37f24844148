#!/usr/bin/env bash
# DDS-Security cost (issue 17): the same hil campaign (tests/lab/lab_transition.yaml.in, 3 points
# x 3 runs, lockstep 200 Hz) on the plain and on the secure local rig, alternating, SETS times.
# Per run: lockstep steps/s of every rig run (the flier's steps_per_s: plant -> SCAS -> plant
# round trips with the trace recorded), the campaign's wall time (node start, discovery and,
# secure, authentication included) and the rig's start-up time alone (driver participant, node
# processes, discovery and handshakes until both nodes are READY: the runner's log line). Prints
# the medians and the secure/plain ratios of each set.
#   tests/bench/security/bench_security.sh CLEARANCE SOURCE_DIR [SETS]
set -euo pipefail
CLEARANCE="$1"; SRC="$2"; SETS="${3:-2}"
[[ "$SETS" =~ ^[1-9]$ ]] || { echo "bench_security: SETS is 1..9" >&2; exit 2; }
export FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/dds/profiles.xml"
unset CLEARRIG_SECURITY_DIR
WORK="$(mktemp -d)"; trap 'rm -rf "$WORK"' EXIT
bash "$SRC/deploy/security/make-pki.sh" "$WORK/pki" > /dev/null
sed -e "s/RIG_MODE/local/" -e '/RIG_DOMAIN/d' "$SRC/tests/lab/lab_transition.yaml.in" > "$WORK/c.yaml"
NAME=bench_security
# shellcheck source=tests/bench/security/pairs.sh
source "$SRC/tests/bench/security/pairs.sh"
run() {  # MODE DB -> "steps_per_s_median wall_s up_s"
  local extra=() t0 t1
  [ "$1" = secure ] && extra=(--security "$WORK/pki")
  t0=$(date +%s.%N)
  "$CLEARANCE" run "$WORK/c.yaml" --db "$2" --quiet "${extra[@]}" > "$2.log" 2>&1 || { tail "$2.log"; exit 1; }
  t1=$(date +%s.%N)
  local sps up
  sps="$(sqlite3 "$2" "SELECT json_extract(r.value, '\$.steps_per_s') FROM hil_runs, json_each(hil_runs.details, '\$.runs') AS r" | median)"
  # The rig's start-up: driver participant, node processes, discovery (and the DDS-Security
  # handshakes) until both nodes are READY, as the runner logs it.
  up="$(sed -n 's/.*rig-plant and rig-scas up on DDS domain [0-9]* after \([0-9.]*\) s.*/\1/p' "$2.log" | head -1)"
  [ -n "$up" ] || { echo "bench_security: no start-up time in $2.log" >&2; exit 1; }
  echo "$sps $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') $up"
}
echo "bench_security: $(date -u +%Y-%m-%dT%H:%M:%SZ), load $(cut -d' ' -f1-3 /proc/loadavg), $SETS sets"
run_pairs
