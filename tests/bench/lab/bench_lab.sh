#!/usr/bin/env bash
# Lab benchmark (issue 25): the rig across namespace links beside the loopback rig, one run.
# deploy/lab/netns-lab.sh builds its own lab (CLEARRIG_LAB_NAME=crbench, subnet 10.77.79:
# never the lab tests'; plant .1, fc .2, ws .3 on a bridge, MTU 1500, multicast off; static
# unicast peers, no discovery server), then per set, in one script:
#   host  bench_rig on this host's loopback profile: rig-plant, rig-scas and bench_rig_peer
#         local children (shared memory between them), the normal bench_rig;
#   lab   bench_rig in ws (the driver and the ping side, ws's lab settings), rig-plant started
#         in plant and rig-scas in fc (--plant-prefix / --scas-prefix "netns-lab.sh exec HOST",
#         each with its host's lab settings), bench_rig_peer in fc: lockstep and the bare Fast
#         DDS ping-pong over UDP across the bridge, real time at 500 Hz (and 1 kHz) across it.
# Sets alternate the order (host, lab / lab, host). Prints a table of the figures and the
# ratios lab/host and rig/bare ping-pong; each bench_rig's full output is kept in the work dir.
# The lab is ALWAYS torn down (trap on exit, also on failure and Ctrl-C).
#
#   sudo tests/bench/lab/bench_lab.sh [--build DIR] [--sets N] [--steps N] [--reps N]
#                                     [--pings N] [--rt-seconds S] [--work DIR] [--strace]
# --strace: every bench_rig runs under strace (sendto/sendmsg of it and its children), checked
# afterwards: host runs send to 127.0.0.1 only, lab runs to the lab subnet or 127.0.0.1, some to
# the subnet, no IPv6. A check of the network rules, not a measurement: tracing every send slows
# the lockstep several times.
#
# Network: the host runs use the loopback profile (127.0.0.1 only, shared memory); the lab runs
# only the lab namespaces' addresses (their only route is the lab subnet; the bridge has no
# uplink), unicast. Every participant is a DdsNode on deploy/dds/profiles.xml (exported as
# FASTRTPS_DEFAULT_PROFILES_FILE and CLEARRIG_DDS_PROFILE). Needs root (CAP_NET_ADMIN): exit 77
# with the reason when namespaces cannot be created; exit 1 on a failed measurement, 2 on bad
# arguments. Every count is bounded below and each bench_rig run is bounded in time.
set -euo pipefail

SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
BUILD="$SRC/build"
SETS=1 STEPS=20000 REPS=3 PINGS=20000 RT_SECONDS=3 WORK="" STRACE=0
usage() { echo "usage: bench_lab.sh [--build DIR] [--sets 1..5] [--steps 1000..200000] [--reps 1..9] [--pings 1000..200000] [--rt-seconds 0.5..10] [--work DIR] [--strace]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="$2"; shift 2 ;;
    --sets) SETS="$2"; shift 2 ;;
    --steps) STEPS="$2"; shift 2 ;;
    --reps) REPS="$2"; shift 2 ;;
    --pings) PINGS="$2"; shift 2 ;;
    --rt-seconds) RT_SECONDS="$2"; shift 2 ;;
    --work) WORK="$2"; shift 2 ;;
    --strace) STRACE=1; shift ;;
    -h|--help) usage ;;
    *) echo "bench_lab: unknown argument '$1'" >&2; usage ;;
  esac
done
in_range() {  # VALUE LOW HIGH: integer in [LOW, HIGH]
  [[ "$1" =~ ^[0-9]+$ ]] && [ "$1" -ge "$2" ] && [ "$1" -le "$3" ]
}
in_range "$SETS" 1 5 || usage
in_range "$STEPS" 1000 200000 || usage
in_range "$REPS" 1 9 || usage
in_range "$PINGS" 1000 200000 || usage
awk -v s="$RT_SECONDS" 'BEGIN { exit !(s + 0 == s && s >= 0.5 && s <= 10) }' || usage
WORK="${WORK:-$BUILD/bench_lab}"

BENCH="$BUILD/tests/bench/rig/bench_rig"
for exe in "$BENCH" "$BUILD/tests/bench/rig/bench_rig_peer" "$BUILD/rig/rig-plant" "$BUILD/rig/rig-scas"; do
  [ -x "$exe" ] || { echo "bench_lab: $exe not built (cmake --build $BUILD --target bench_rig bench_rig_peer rig-plant rig-scas)" >&2; exit 2; }
done
if [ "$(id -u)" != 0 ]; then
  echo "bench_lab: SKIPPED: needs root (CAP_NET_ADMIN) to create network namespaces" >&2
  exit 77
fi

export CLEARRIG_LAB_NAME=crbench
export CLEARRIG_LAB_SUBNET=10.77.79
export CLEARRIG_LAB_DISCOVERY=peers  # static unicast peers: no discovery server process
export FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/dds/profiles.xml"
export CLEARRIG_DDS_PROFILE="$FASTRTPS_DEFAULT_PROFILES_FILE"
LAB="$SRC/deploy/lab/netns-lab.sh"
# The host runs must see no lab setting of the caller's environment.
unset CLEARRIG_LAB_INTERFACE CLEARRIG_LAB_PEERS CLEARRIG_DISCOVERY_SERVER

mkdir -p "$WORK"
# One bench_lab at a time: a crbench lab that exists while we hold the lock is a leftover of a
# killed run (SIGKILL skips the trap) and ours to remove.
LOCK=/tmp/clearrig-bench-lab.lock
exec 9> "$LOCK"
flock -n 9 || { echo "bench_lab: another bench_lab.sh holds $LOCK" >&2; exit 1; }
if ip netns list 2>/dev/null | awk '{print $1}' | grep -qx "${CLEARRIG_LAB_NAME}-br"; then
  echo "bench_lab: removing a leftover '$CLEARRIG_LAB_NAME' lab"
  "$LAB" down
fi

RUN_PID=""
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "$RUN_PID" ]; then kill -TERM "$RUN_PID" 2>/dev/null || true; fi
  # `down` SIGKILLs every process left in the lab's namespaces, then removes them.
  "$LAB" down >/dev/null 2>&1 || true
  if ip netns list 2>/dev/null | grep -q "^${CLEARRIG_LAB_NAME}-"; then
    echo "bench_lab: WARNING: namespaces of '$CLEARRIG_LAB_NAME' are left: $(ip netns list | grep "^${CLEARRIG_LAB_NAME}-" | tr '\n' ' ')" >&2
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'echo "bench_lab: interrupted" >&2; exit 130' INT TERM

set +e
"$LAB" up > "$WORK/lab-up.log" 2>&1
rc=$?
set -e
if [ $rc = 77 ]; then
  cat "$WORK/lab-up.log" >&2
  echo "bench_lab: SKIPPED: cannot create network namespaces" >&2
  exit 77
fi
[ $rc = 0 ] || { cat "$WORK/lab-up.log" >&2; echo "bench_lab: netns-lab.sh up failed (exit $rc)" >&2; exit 1; }
cat "$WORK/lab-up.log"
# The lab hosts reach nothing but the lab subnet: their only route is the subnet's.
for h in plant fc ws; do
  routes="$(ip -n "${CLEARRIG_LAB_NAME}-$h" -4 route show | grep -v "^${CLEARRIG_LAB_SUBNET}\.0/24 " || true)"
  [ -z "$routes" ] || { echo "bench_lab: $h has routes beyond the lab subnet: $routes" >&2; exit 1; }
done

# A bench_rig run may take: discovery and warm-up, (reps x steps) lockstep steps at >= 200
# steps/s, 2 x pings round trips at >= 200/s, the sleep loops and real-time runs, the in-node
# waits. Beyond that it is stuck.
LIMIT_S=$(awk -v st="$STEPS" -v r="$REPS" -v p="$PINGS" -v t="$RT_SECONDS" \
  'BEGIN { printf "%d", 90 + (st * r + 2000) / 200 + 2 * p / 200 + 8 * t }')
BENCH_ARGS=(--steps "$STEPS" --reps "$REPS" --pings "$PINGS" --rt-seconds "$RT_SECONDS" --no-inprocess)

run_bench() {  # TAG KIND(host|lab): one bench_rig run, figures in WORK/TAG.fig, output in WORK/TAG.log
  local tag="$1" kind="$2" rc=0
  local cmd=(timeout -k 10 "$LIMIT_S")
  # shellcheck disable=SC2054  # the comma belongs to strace's -e argument
  if [ "$STRACE" = 1 ]; then cmd+=(strace -f -qq -e trace=sendto,sendmsg -o "$WORK/$tag.strace"); fi
  if [ "$kind" = lab ]; then
    cmd+=("$LAB" exec ws "$BENCH" "${BENCH_ARGS[@]}" --figures "$WORK/$tag.fig"
          --plant-prefix "$LAB exec plant" --scas-prefix "$LAB exec fc" --peer-prefix "$LAB exec fc")
  else
    cmd+=("$BENCH" "${BENCH_ARGS[@]}" --figures "$WORK/$tag.fig")
  fi
  echo "bench_lab: $tag: ${cmd[*]}" | tee "$WORK/$tag.log"
  rm -f "$WORK/$tag.fig"
  "${cmd[@]}" >> "$WORK/$tag.log" 2>&1 &
  RUN_PID=$!
  wait "$RUN_PID" || rc=$?
  RUN_PID=""
  if [ $rc != 0 ] || [ ! -s "$WORK/$tag.fig" ]; then
    tail -30 "$WORK/$tag.log" >&2
    [ $rc = 124 ] && echo "bench_lab: $tag: bench_rig did not finish within $LIMIT_S s" >&2
    echo "bench_lab: $tag: bench_rig failed (exit $rc), output in $WORK/$tag.log" >&2
    exit 1
  fi
}
fig() { awk -v k="$2" '$1 == k { v = $2 } END { if (v == "") v = "nan"; print v }' "$1"; }
f0() { awk -v v="$1" 'BEGIN { printf "%.0f", v }'; }
f1() { awk -v v="$1" 'BEGIN { printf "%.1f", v }'; }
f2() { awk -v v="$1" 'BEGIN { printf "%.2f", v }'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { if (b == 0) print "-"; else printf "%.2f", a / b }'; }

echo "bench_lab: $(date -u '+%Y-%m-%d %H:%M:%S UTC'), load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) CPUs;" \
     "$SETS set(s) of --steps $STEPS --reps $REPS --pings $PINGS --rt-seconds $RT_SECONDS; limit $LIMIT_S s per run"
for s in $(seq "$SETS"); do
  if [ $((s % 2)) = 1 ]; then order=(host lab); else order=(lab host); fi
  for kind in "${order[@]}"; do run_bench "set$s-$kind" "$kind"; done
done
echo "bench_lab: done $(date -u '+%Y-%m-%d %H:%M:%S UTC'), load average $(cut -d' ' -f1-3 /proc/loadavg)"

status=0
if [ "$STRACE" = 1 ]; then
  dests() { grep -ho 'sin_addr=inet_addr("[0-9.]*")' "$@" | sed 's/.*("\(.*\)")/\1/' | sort | uniq -c; }
  for s in $(seq "$SETS"); do
    for kind in host lab; do
      f="$WORK/set$s-$kind.strace"
      allowed='^127\.0\.0\.1$'
      [ "$kind" = lab ] && allowed="^127\.0\.0\.1\$|^${CLEARRIG_LAB_SUBNET//./\\.}\."
      echo "bench_lab: set $s $kind: IPv4 send destinations: $(dests "$f" | awk '{ printf "%s x%s ", $2, $1 }')"
      bad="$(dests "$f" | awk '{ print $2 }' | grep -Ev "$allowed" || true)"
      [ -z "$bad" ] || { echo "bench_lab: set $s $kind: sends outside the allowed addresses: $bad" >&2; status=1; }
      if grep -q 'sin6_' "$f"; then echo "bench_lab: set $s $kind: IPv6 sends" >&2; status=1; fi
      if [ "$kind" = lab ] && ! dests "$f" | awk '{ print $2 }' | grep -q "^${CLEARRIG_LAB_SUBNET}\."; then
        echo "bench_lab: set $s lab: no send to the lab subnet" >&2; status=1
      fi
    done
  done
fi

# Sanity: the lab run must have crossed the link (UDP packets on the plant's and the peer's lab
# interface every step).
echo
echo "| set | path | lockstep steps/s (median of $REPS) | step p50 / p99 (us) | bare DDS ping-pong round trips/s | p50 / p99 (us) | rig / bare (rate) | plant link packets / step | peer link packets / round trip | 500 Hz plant lateness p50 / p99 (us), late / overruns | 1 kHz p50 / p99 (us) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
for s in $(seq "$SETS"); do
  for kind in host lab; do
    F="$WORK/set$s-$kind.fig"
    echo "| $s | $kind | $(f0 "$(fig "$F" rig_steps_per_s)") | $(f1 "$(fig "$F" rig_cycle_p50_us)") / $(f1 "$(fig "$F" rig_cycle_p99_us)")" \
         "| $(f0 "$(fig "$F" dds_per_s)") | $(f1 "$(fig "$F" dds_p50_us)") / $(f1 "$(fig "$F" dds_p99_us)")" \
         "| $(ratio "$(fig "$F" rig_steps_per_s)" "$(fig "$F" dds_per_s)")" \
         "| $(f2 "$(fig "$F" rig_plant_packets_per_step)") | $(f2 "$(fig "$F" dds_peer_packets_per_rt)")" \
         "| $(f1 "$(fig "$F" rt500_plant_p50_us)") / $(f1 "$(fig "$F" rt500_plant_p99_us)"), $(f0 "$(fig "$F" rt500_plant_late)") / $(f0 "$(fig "$F" rt500_plant_overruns)") of $(f0 "$(fig "$F" rt500_plant_loops)")" \
         "| $(f1 "$(fig "$F" rt1000_plant_p50_us)") / $(f1 "$(fig "$F" rt1000_plant_p99_us)") |"
    [ "$(fig "$F" rig_identical)" = 1 ] || { echo "bench_lab: set $s $kind: lockstep runs not bit-identical" >&2; status=1; }
    if [ "$(fig "$F" rt500_complete)" != 1 ]; then
      echo "bench_lab: set $s $kind: the 500 Hz run was incomplete (rig fault: see $WORK/set$s-$kind.log)" >&2
      [ "$STRACE" = 1 ] || status=1  # traced, real time is not expected to hold
    fi
  done
  L="$WORK/set$s-lab.fig" H="$WORK/set$s-host.fig"
  awk -v p="$(fig "$L" rig_plant_packets_per_step)" -v q="$(fig "$L" dds_peer_packets_per_rt)" 'BEGIN { exit !(p >= 1 && q >= 1) }' ||
    { echo "bench_lab: set $s: the lab run did not cross the link (packets/step plant $(fig "$L" rig_plant_packets_per_step), peer $(fig "$L" dds_peer_packets_per_rt)): suspect the measurement" >&2; status=1; }
done
echo
echo "| set | lockstep lab / host | bare ping-pong lab / host | step p50 lab / host | rig / bare: host, lab | 500 Hz lateness p50 lab / host | p99 lab / host |"
echo "|---|---|---|---|---|---|---|"
for s in $(seq "$SETS"); do
  L="$WORK/set$s-lab.fig" H="$WORK/set$s-host.fig"
  echo "| $s | $(ratio "$(fig "$L" rig_steps_per_s)" "$(fig "$H" rig_steps_per_s)")" \
       "| $(ratio "$(fig "$L" dds_per_s)" "$(fig "$H" dds_per_s)")" \
       "| $(ratio "$(fig "$L" rig_cycle_p50_us)" "$(fig "$H" rig_cycle_p50_us)")" \
       "| $(ratio "$(fig "$H" rig_steps_per_s)" "$(fig "$H" dds_per_s)"), $(ratio "$(fig "$L" rig_steps_per_s)" "$(fig "$L" dds_per_s)")" \
       "| $(ratio "$(fig "$L" rt500_plant_p50_us)" "$(fig "$H" rt500_plant_p50_us)")" \
       "| $(ratio "$(fig "$L" rt500_plant_p99_us)" "$(fig "$H" rt500_plant_p99_us)") |"
done
echo
echo "| set | path | CPU ms / 1000 lockstep steps (median run): rig-plant, rig-scas, driver | machine softirq ms / 1000 steps |"
echo "|---|---|---|---|"
for s in $(seq "$SETS"); do
  for kind in host lab; do
    F="$WORK/set$s-$kind.fig"
    echo "| $s | $kind | $(f1 "$(fig "$F" rig_cpu_ms_per_kstep_plant)"), $(f1 "$(fig "$F" rig_cpu_ms_per_kstep_scas)"), $(f1 "$(fig "$F" rig_cpu_ms_per_kstep_driver)") | $(f1 "$(fig "$F" rig_softirq_ms_per_kstep)") |"
  done
done
echo
echo "bench_lab: single lockstep runs (steps/s):"
for s in $(seq "$SETS"); do
  for kind in host lab; do
    echo "  set $s $kind: $(awk '$1 ~ /^rig_steps_per_s_run/ { printf "%.0f ", $2 }' "$WORK/set$s-$kind.fig")"
  done
done
grep -h "network namespaces" "$WORK"/set1-*.log | sed 's/^/  /'
[ $status = 0 ] && echo "bench_lab: PASS (output in $WORK)" || echo "bench_lab: FAILED checks above (output in $WORK)"
exit $status
