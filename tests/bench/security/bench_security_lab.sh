#!/usr/bin/env bash
# DDS-Security across the namespace link (issue 17): the lab campaign's hil points
# (tests/lab/lab_transition.yaml.in, 3 points x 3 runs, lockstep 200 Hz) flown from the
# workstation namespace on rig-plant (plant namespace) and rig-scas (fc namespace) over the lab
# bridge, plain and secure, alternating SETS times (deploy/lab/netns-lab.sh: its own lab
# "crseclab", subnet 10.77.78, static unicast peers, no discovery server). Per campaign: the
# median lockstep steps/s of its runs, the wall time, and the driver's start-up time on the
# attached rig (driver participant created, nodes discovered, handshakes done, both READY: the
# runner's log line), with the nodes started fresh for each campaign. Verdicts of each pair are
# compared. The lab is always torn down (trap).
#   sudo tests/bench/security/bench_security_lab.sh CLEARANCE RIG_PLANT RIG_SCAS SOURCE_DIR [SETS]
set -euo pipefail
CLEARANCE="$1"; PLANT="$2"; SCAS="$3"; SRC="$4"; SETS="${5:-2}"
[[ "$SETS" =~ ^[1-5]$ ]] || { echo "bench_security_lab: SETS is 1..5" >&2; exit 2; }
[ "$(id -u)" = 0 ] || { echo "bench_security_lab: SKIPPED: needs root (network namespaces)" >&2; exit 77; }
export CLEARRIG_LAB_NAME=crseclab CLEARRIG_LAB_SUBNET=10.77.78 CLEARRIG_LAB_DISCOVERY=peers
export FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/dds/profiles.xml" CLEARRIG_DDS_PROFILE="$SRC/deploy/dds/profiles.xml"
unset CLEARRIG_SECURITY_DIR CLEARRIG_LAB_INTERFACE CLEARRIG_LAB_PEERS CLEARRIG_DISCOVERY_SERVER
LAB="$SRC/deploy/lab/netns-lab.sh"
DOMAIN=77
WORK="$(mktemp -d)"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  "$LAB" down >/dev/null 2>&1 || true
  rm -rf "$WORK"
}
trap cleanup EXIT
"$LAB" up > "$WORK/lab.log" 2>&1 || { rc=$?; cat "$WORK/lab.log" >&2; exit "$rc"; }
bash "$SRC/deploy/security/make-pki.sh" "$WORK/pki" > /dev/null
sed -e "s/RIG_MODE/attach/" -e "s/RIG_DOMAIN/$DOMAIN/" "$SRC/tests/lab/lab_transition.yaml.in" > "$WORK/c.yaml"
stop_nodes() {  # SIGTERM to every process of the plant and fc hosts, then reap the wrappers
  local h p
  for h in plant fc; do
    for p in $(ip netns pids "${CLEARRIG_LAB_NAME}-$h" 2>/dev/null); do kill -TERM "$p" 2>/dev/null || true; done
  done
  for p in "${PIDS[@]}"; do wait "$p" 2>/dev/null || true; done
  PIDS=()
}
NAME=bench_security_lab
# shellcheck source=tests/bench/security/pairs.sh
source "$SRC/tests/bench/security/pairs.sh"
run() {  # MODE DB -> "steps_per_s_median wall_s up_s"
  local sec=() t0 t1 sps up
  [ "$1" = secure ] && sec=(--security "$WORK/pki")
  "$LAB" exec plant "$PLANT" --domain "$DOMAIN" "${sec[@]}" --idle-exit-s 120 > "$2.plant.log" 2>&1 & PIDS+=($!)
  "$LAB" exec fc "$SCAS" --domain "$DOMAIN" "${sec[@]}" --idle-exit-s 120 > "$2.scas.log" 2>&1 & PIDS+=($!)
  t0=$(date +%s.%N)
  "$LAB" exec ws "$CLEARANCE" run "$WORK/c.yaml" --db "$2" --quiet "${sec[@]}" > "$2.log" 2>&1 || { tail "$2.log" >&2; exit 1; }
  t1=$(date +%s.%N)
  stop_nodes
  sps="$(sqlite3 "$2" "SELECT json_extract(r.value, '\$.steps_per_s') FROM hil_runs, json_each(hil_runs.details, '\$.runs') AS r" | median)"
  up="$(sed -n 's/.*attached to the rig on DDS domain [0-9]* after \([0-9.]*\) s.*/\1/p' "$2.log" | head -1)"
  [ -n "$up" ] || { echo "bench_security_lab: no start-up time in $2.log" >&2; exit 1; }
  echo "$sps $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') $up"
}
echo "bench_security_lab: $(date -u +%Y-%m-%dT%H:%M:%SZ), load $(cut -d' ' -f1-3 /proc/loadavg), $SETS sets, across the lab bridge"
run_pairs
