#!/usr/bin/env bash
# The rig across a lab network (issue 25, docs/lab.md), on one machine: deploy/lab/netns-lab.sh
# builds three namespaces on a bridge (plant SUBNET.1, flight computer SUBNET.2, workstation
# SUBNET.3; MTU 1500, multicast off), the Fast DDS discovery server runs on the workstation,
# rig-plant and rig-scas on their hosts, `clearance run` (rig: {mode: attach}) on the
# workstation. Checks:
#   1. the demo's hil_transition points flown across the namespaces store verdicts and margins
#      bit-identical to the same campaign on the loopback rig (mode local);
#   2. every node's sends (strace sendto/sendmsg) go to the lab subnet or loopback only, and
#      `clearance self-check --peers` on the workstation lists the plant and the SCAS on their
#      hosts' lab addresses with every endpoint matching the profile;
#   3. the flight computer's link cut mid-run: that run ends as a rig fault within 3 s (the
#      time is printed), nothing is stored as pass/fail for it; the link comes back, the point
#      is retried and the campaign completes with the loopback verdicts;
#   4. dsrestart: the discovery server killed (SIGKILL) and restarted mid-campaign: the campaign
#      completes with the loopback verdicts (matched participants keep talking without it);
#   5. scasrestart: the flight computer's rig-scas killed (SIGKILL) mid-run and started again:
#      the run in flight ends as a rig fault, never a verdict, the point is retried, the campaign
#      completes, the later points are the loopback verdicts;
#   6. tracedrop: rig-plant drops trace block 2 of its first two runs (--inject-trace-drop 2:2,
#      a block lost on the link past reliability): the point's run and its retry end as rig
#      faults naming the block, the point is stored as rig_fault, never pass/fail; the later
#      points are the loopback verdicts;
#   7. clockskew: the flight computer's CLOCK_MONOTONIC 5000 s ahead of the plant's (a time
#      namespace): verdicts bit-identical to the loopback rig, and every run's causal clock
#      offset interval (docs/icd.md) holds +5000 s across the lab and 0 on the loopback rig;
#   8. secure: DDS-Security (deploy/security/make-pki.sh, static peers discovery): the nodes and
#      the workstation with their identities give the loopback verdicts; a participant without
#      a certificate, on a fourth host of its own (rogue, CLEARRIG_LAB_ROGUE=1) and on the
#      workstation, discovers the rig's participants but none of their endpoints.
# Needs root (CAP_NET_ADMIN) and strace: without them it prints SKIPPED and exits 77. Always
# tears its namespaces down (trap), also on failure.
#   tests/lab/lab_rig_test.sh CLEARANCE RIG_PLANT RIG_SCAS SOURCE_DIR WORK_DIR [case...]
set -euo pipefail
CLEARANCE="$1"; PLANT="$2"; SCAS="$3"; SRC="$4"; WORK="$5"; shift 5
CASES=("$@"); [ ${#CASES[@]} -gt 0 ] || CASES=(verdicts strace linkdown dsrestart scasrestart tracedrop clockskew secure)
export CLEARRIG_LAB_NAME="crl$$"
export CLEARRIG_LAB_ROGUE=1  # a fourth host on the lab network, no peer of the rig's (case secure)
export CLEARRIG_LAB_SUBNET="10.77.$(( $$ % 200 + 20 ))"
LAB="$SRC/deploy/lab/netns-lab.sh"
PROFILE="$SRC/deploy/dds/profiles.xml"
export CLEARRIG_DDS_PROFILE="$PROFILE"
DOMAIN=$(( $$ % 100 + 120 ))
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIPPED: $*"; exit 77; }

[ "$(id -u)" = 0 ] || skip "needs root (CAP_NET_ADMIN) to create network namespaces"
command -v strace >/dev/null || skip "strace is not installed"
command -v sqlite3 >/dev/null || skip "sqlite3 is not installed"
command -v fastdds >/dev/null || skip "fastdds (fastdds-tools) is not installed"

rm -rf "$WORK"; mkdir -p "$WORK"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 0.5
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  "$LAB" down >/dev/null 2>&1 || true
}
trap cleanup EXIT
"$LAB" up > "$WORK/lab.log" 2>&1 || { rc=$?; cat "$WORK/lab.log"; [ $rc = 77 ] && skip "cannot create namespaces"; fail "netns-lab.sh up"; }
WS="$("$LAB" addr ws)"

campaign() {  # MODE FILE
  sed -e "s/RIG_MODE/$1/" "$SRC/tests/lab/lab_transition.yaml.in" |
    if [ "$1" = attach ]; then sed -e "s/RIG_DOMAIN/$DOMAIN/"; else sed -e '/RIG_DOMAIN/d'; fi > "$2"
}
verdicts() {  # DB -> "point verdict margin" lines, margins as stored (17 significant digits)
  sqlite3 "$1" "SELECT point_index, verdict, printf('%.17g', margin), printf('%.17g', model_margin) FROM hil_runs ORDER BY point_index"
}

# The loopback reference: the same points on the local rig of this host.
campaign local "$WORK/loopback.yaml"
"$CLEARANCE" run "$WORK/loopback.yaml" --db "$WORK/loopback.db" --quiet > "$WORK/loopback.log" 2>&1 ||
  { cat "$WORK/loopback.log"; fail "loopback run"; }
verdicts "$WORK/loopback.db" > "$WORK/loopback.txt"
[ "$(wc -l < "$WORK/loopback.txt")" = 3 ] || fail "loopback run stored $(wc -l < "$WORK/loopback.txt") points, expected 3"
grep -q rig_fault "$WORK/loopback.txt" && fail "loopback run has a rig fault: $(cat "$WORK/loopback.txt")"

PLANT_ARGS=()  # extra rig-plant arguments (fault injection)
SCAS_WRAP=()   # a command rig-scas runs under (a time namespace)
start_lab_rig() {  # TAG: discovery server on ws, rig-plant on plant, rig-scas on fc, under strace
  local tag="$1"
  start_ds "$tag"
  "$LAB" exec plant bash -c "$(declare -f traced); TRACE=$TRACE; traced \"\$@\"" _ "$WORK/$tag-plant.strace" \
    "$PLANT" --domain "$DOMAIN" "${PLANT_ARGS[@]}" > "$WORK/$tag-plant.log" 2>&1 &
  PIDS+=($!)
  start_scas "$tag"
}
stop_lab_rig() {  # SIGTERM to every process of the three hosts (not to strace), bounded wait
  local h p i
  for h in plant fc ws; do
    for p in $(ip netns pids "${CLEARRIG_LAB_NAME}-$h" 2>/dev/null); do
      [ "$(cat /proc/$p/comm 2>/dev/null)" = strace ] || kill -TERM "$p" 2>/dev/null || true
    done
  done
  for i in $(seq 50); do
    local alive=0
    for p in "${PIDS[@]}"; do kill -0 "$p" 2>/dev/null && alive=1; done
    [ "$alive" = 0 ] && break
    sleep 0.1
  done
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
  PIDS=()
}
kill_on() {  # HOST COMM: SIGKILL the processes of HOST whose command name starts with COMM
  local p
  for p in $(ip netns pids "${CLEARRIG_LAB_NAME}-$1" 2>/dev/null); do
    case "$(cat /proc/$p/comm 2>/dev/null)" in "$2"*) kill -KILL "$p" 2>/dev/null || true ;; esac
  done
}
TRACE=1  # 0: the nodes run without strace (the restart cases: lockstep over UDP is ~5x faster)
traced() {  # FILE CMD...: CMD, under strace (sendto/sendmsg into FILE) when TRACE=1
  local f="$1"; shift
  if [ "$TRACE" = 1 ]; then strace -f -qq -e trace=sendto,sendmsg -o "$f" "$@"; else "$@"; fi
}
start_ds() {  # TAG
  "$LAB" exec ws bash -c "$(declare -f traced); TRACE=$TRACE; traced \"\$@\"" _ "$WORK/$1-ds.strace" \
    fastdds discovery -i 0 -l "$WS" -p 11811 > "$WORK/$1-ds.log" 2>&1 &
  PIDS+=($!)
}
start_scas() {  # TAG
  "$LAB" exec fc bash -c "$(declare -f traced); TRACE=$TRACE; traced \"\$@\"" _ "$WORK/$1-scas.strace" \
    "${SCAS_WRAP[@]}" "$SCAS" --domain "$DOMAIN" > "$WORK/$1-scas.log" 2>&1 &
  PIDS+=($!)
}
finish_run() {  # PID TAG: bounded wait for the campaign, then its stored verdicts in TAG.txt
  local i
  for i in $(seq 2400); do kill -0 "$1" 2>/dev/null || break; sleep 0.1; done
  kill -0 "$1" 2>/dev/null && { kill -KILL "$1"; tail -20 "$WORK/$2-run.log"; fail "$2: the campaign did not finish within 240 s"; }
  wait "$1" || { tail -20 "$WORK/$2-run.log"; fail "$2: the campaign failed"; }
  stop_lab_rig
  verdicts "$WORK/$2.db" > "$WORK/$2.txt"
  [ "$(wc -l < "$WORK/$2.txt")" = 3 ] || fail "$2: the campaign stored $(wc -l < "$WORK/$2.txt") points"
}
wait_for() {  # PATTERN FILE SECONDS: until a line of FILE matches, else fail
  local i
  for i in $(seq $(( $3 * 10 ))); do grep -q "$1" "$2" 2>/dev/null && return 0; sleep 0.1; done
  fail "no '$1' in $2 within $3 s"
}
offsets() {  # DB -> "lo hi" of every run's scas_clock_offset_ns (ns)
  sqlite3 "$1" "SELECT json_extract(r.value, '\$.scas_clock_offset_ns.lo'), json_extract(r.value, '\$.scas_clock_offset_ns.hi')
                FROM hil_runs, json_each(hil_runs.details, '\$.runs') AS r ORDER BY hil_runs.point_index, r.key" | tr '|' ' '
}
check_offsets() {  # DB THETA_NS TAG: every run's interval holds THETA, narrower than 50 ms
  local n
  n="$(offsets "$1" | wc -l)"
  [ "$n" -ge 3 ] || fail "$3: $n runs with a clock offset in $1"
  offsets "$1" | awk -v th="$2" -v tag="$3" '
    { if ($1 == "" || $2 == "" || $1 > th || $2 < th || $2 - $1 > 50e6) { printf "FAIL: %s: run %d: offset interval [%s, %s] ns does not hold %s within 50 ms\n", tag, NR, $1, $2, th; bad = 1 }
      w = $2 - $1; if (NR == 1 || w < wmin) wmin = w; if (w > wmax) wmax = w }
    END { if (!bad) printf "%s: %d runs, clock offset interval holds %.0f s, width %.3f..%.3f ms\n", tag, NR, th / 1e9, wmin / 1e6, wmax / 1e6; exit bad }' ||
    exit 1
}
check_sends() {  # FILE...: every IPv4 destination is in the lab subnet or 127.0.0.1
  local bad
  bad="$(grep -ho 'sin_addr=inet_addr("[0-9.]*")' "$@" | sed 's/.*("\(.*\)")/\1/' | sort -u |
         grep -v -e "^${CLEARRIG_LAB_SUBNET}\." -e '^127\.0\.0\.1$' || true)"
  [ -z "$bad" ] || fail "sends to addresses outside the lab subnet and loopback: $bad"
  local n; n="$(grep -ho 'sin_addr=inet_addr("[0-9.]*")' "$@" | grep -c "\"${CLEARRIG_LAB_SUBNET}\." || true)"
  [ "$n" -gt 0 ] || fail "no UDP send to the lab subnet in $*"
  grep -q 'sin6_' "$@" && fail "IPv6 sends in $*"
  return 0
}

for c in "${CASES[@]}"; do
  case "$c" in
    verdicts|strace)
      [ -f "$WORK/lab.txt" ] && continue
      campaign attach "$WORK/lab.yaml"
      start_lab_rig lab
      # The workstation lists the rig it discovers: both nodes, on their hosts' lab addresses,
      # every endpoint matching the profile.
      "$LAB" exec ws "$CLEARANCE" self-check --peers --domain "$DOMAIN" --wait 5 --expect plant,scas > "$WORK/lab-peers.txt" 2>&1 ||
        { cat "$WORK/lab-peers.txt"; fail "self-check --peers from the workstation"; }
      PLANT_IP="$("$LAB" addr plant)"; FC_IP="$("$LAB" addr fc)"
      awk -v ip="UDPv4:[$PLANT_IP]" '/^  plant /{p=1; next} /^  [a-z]/{p=0} p && index($0, ip){f=1} END{exit !f}' "$WORK/lab-peers.txt" ||
        { cat "$WORK/lab-peers.txt"; fail "self-check --peers: the plant is not listed on $PLANT_IP"; }
      awk -v ip="UDPv4:[$FC_IP]" '/^  scas /{p=1; next} /^  [a-z]/{p=0} p && index($0, ip){f=1} END{exit !f}' "$WORK/lab-peers.txt" ||
        { cat "$WORK/lab-peers.txt"; fail "self-check --peers: the SCAS is not listed on $FC_IP"; }
      grep -q "0 endpoint mismatch" "$WORK/lab-peers.txt" || { cat "$WORK/lab-peers.txt"; fail "self-check --peers: mismatches"; }
      echo "self-check --peers: plant on $PLANT_IP, SCAS on $FC_IP, every endpoint matches the profile"
      "$LAB" exec ws "$CLEARANCE" run "$WORK/lab.yaml" --db "$WORK/lab.db" --quiet > "$WORK/lab-run.log" 2>&1 ||
        { tail -30 "$WORK/lab-run.log" "$WORK"/lab-*.log; fail "lab run"; }
      stop_lab_rig
      verdicts "$WORK/lab.db" > "$WORK/lab.txt"
      diff "$WORK/loopback.txt" "$WORK/lab.txt" || fail "verdicts across the lab differ from the loopback rig"
      echo "verdicts: the 3 points across the namespaces are bit-identical to the loopback rig"
      cat "$WORK/lab.txt"
      check_sends "$WORK"/lab-*.strace
      grep -q 'discovery server' "$WORK/lab-plant.log" || fail "rig-plant does not log its discovery mode"
      echo "strace: every send of the discovery server, rig-plant and rig-scas went to ${CLEARRIG_LAB_SUBNET}.x or 127.0.0.1"
      ;;
    linkdown)
      # The flight computer's link goes down while the first point flies: that run is a rig
      # fault, never a verdict; the link comes back while the driver heals the rig (it waits for
      # the nodes up to its node timeout, 15 s), the point is retried and stored as the loopback
      # verdict, and the campaign completes with the loopback verdicts. Untraced nodes (the
      # sends are checked in case strace): a traced lab point takes ~50 s, an untraced one ~5 s.
      TRACE=0
      campaign attach "$WORK/cut.yaml"
      start_lab_rig cut
      "$LAB" exec ws "$CLEARANCE" run "$WORK/cut.yaml" --db "$WORK/cut.db" > "$WORK/cut-run.log" 2>&1 &
      run=$!
      wait_for "stage 1/1" "$WORK/cut-run.log" 60
      sleep 1.5
      t_down=$(date +%s.%N)
      "$LAB" link fc down
      # "rig: run N ended as a rig fault" comes when the driver learns of the fault, before it
      # heals the rig; "hil: rig fault ... retrying once" once the heal found both nodes again.
      wait_for "ended as a rig fault" "$WORK/cut-run.log" 30
      t_fault=$(date +%s.%N)
      sleep 2
      "$LAB" link fc up
      t_up=$(date +%s.%N)
      wait_for "hil: rig fault" "$WORK/cut-run.log" 60
      t_healed=$(date +%s.%N)
      for i in $(seq 2400); do kill -0 "$run" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$run" 2>/dev/null && { kill -KILL "$run"; fail "the campaign did not finish within 240 s after the link came back"; }
      wait "$run" || { tail -20 "$WORK/cut-run.log"; fail "campaign with the link cut failed"; }
      stop_lab_rig
      verdicts "$WORK/cut.db" > "$WORK/cut.txt"
      grep "rig fault" "$WORK/cut-run.log"
      diff "$WORK/loopback.txt" "$WORK/cut.txt" ||
        fail "linkdown: the stored verdicts differ from the loopback rig (the cut point must be retried once the link is back)"
      [ "$(grep -c 'ended as a rig fault' "$WORK/cut-run.log")" = 1 ] ||
        fail "linkdown: the retry after the link came back was a rig fault too"
      awk -v a="$t_down" -v b="$t_fault" -v u="$t_up" -v c="$t_healed" 'BEGIN { printf "linkdown: rig fault %.2f s after the link went down; link up %.2f s after it, rig healed and the point retried %.2f s after the link came back; all 3 points identical to the loopback rig\n", b - a, u - a, c - u }'
      # The bound (docs/lab.md): the SCAS's actuator liveliness lease (0.5 s) runs out, the
      # lockstep plant gives up 0.6 s into a wait once no live writer is left, the driver takes
      # its status within a poll; 3 s leaves room for a loaded 2-core machine.
      awk -v a="$t_down" -v b="$t_fault" 'BEGIN { exit !(b - a < 3.0) }' ||
        fail "the rig fault came more than 3 s after the link went down"
      ;;
    dsrestart)
      TRACE=0
      campaign attach "$WORK/ds.yaml"
      start_lab_rig ds
      "$LAB" exec ws "$CLEARANCE" run "$WORK/ds.yaml" --db "$WORK/ds.db" > "$WORK/ds-run.log" 2>&1 &
      run=$!
      wait_for "stage 1/1" "$WORK/ds-run.log" 60
      sleep 1.5
      kill_on ws fast-discovery
      kill_on ws fastdds
      sleep 1
      for p in $(ip netns pids "${CLEARRIG_LAB_NAME}-ws"); do
        case "$(cat /proc/$p/comm 2>/dev/null)" in fast-discovery*|fastdds) fail "dsrestart: the discovery server survived SIGKILL" ;; esac
      done
      kill -0 "$run" 2>/dev/null || fail "dsrestart: the campaign ended before the discovery server was restarted"
      start_ds ds2
      wait_for "Server is running" "$WORK/ds2-ds.log" 20
      finish_run "$run" ds
      diff "$WORK/loopback.txt" "$WORK/ds.txt" || fail "dsrestart: verdicts differ from the loopback rig"
      echo "dsrestart: discovery server killed and restarted mid-campaign; the 3 points are bit-identical to the loopback rig"
      ;;
    scasrestart)
      TRACE=0
      campaign attach "$WORK/sr.yaml"
      start_lab_rig sr
      "$LAB" exec ws "$CLEARANCE" run "$WORK/sr.yaml" --db "$WORK/sr.db" > "$WORK/sr-run.log" 2>&1 &
      run=$!
      wait_for "stage 1/1" "$WORK/sr-run.log" 60
      sleep 1.5
      kill_on fc rig-scas
      wait_for "ended as a rig fault" "$WORK/sr-run.log" 30
      kill -0 "$run" 2>/dev/null || fail "scasrestart: the campaign ended before rig-scas was restarted"
      start_scas sr2
      finish_run "$run" sr
      first="$(head -1 "$WORK/sr.txt" | cut -d'|' -f2)"
      case "$first" in
        rig_fault) ;;
        pass|fail) [ "$(head -1 "$WORK/sr.txt")" = "$(head -1 "$WORK/loopback.txt")" ] ||
                     fail "scasrestart: the point flown across the restart was stored as $first with another margin than the loopback rig" ;;
        *) fail "scasrestart: unexpected verdict '$first'" ;;
      esac
      diff <(tail -n +2 "$WORK/loopback.txt") <(tail -n +2 "$WORK/sr.txt") ||
        fail "scasrestart: the points flown after the restart differ from the loopback rig"
      grep "hil: rig fault" "$WORK/sr-run.log" || true
      echo "scasrestart: rig-scas killed mid-run and restarted; point 0 stored as $first; points 1-2 identical to the loopback rig"
      ;;
    tracedrop)
      TRACE=0
      PLANT_ARGS=(--inject-trace-drop 2:2)
      campaign attach "$WORK/td.yaml"
      start_lab_rig td
      PLANT_ARGS=()
      "$LAB" exec ws "$CLEARANCE" run "$WORK/td.yaml" --db "$WORK/td.db" > "$WORK/td-run.log" 2>&1 &
      finish_run $! td
      grep -q "fault injection: trace block 2 of run" "$WORK/td-plant.log" || fail "tracedrop: rig-plant dropped no block"
      [ "$(head -1 "$WORK/td.txt" | cut -d'|' -f2)" = rig_fault ] ||
        fail "tracedrop: the point whose trace lost a block was stored as $(head -1 "$WORK/td.txt")"
      fault="$(sqlite3 "$WORK/td.db" "SELECT fault FROM hil_runs WHERE point_index = 0")"
      case "$fault" in *"block 2 missing"*) ;; *) fail "tracedrop: the stored fault does not name the block: $fault" ;; esac
      [ "$(grep -c 'trace incomplete: block 2 missing' "$WORK/td-run.log")" -ge 2 ] ||
        fail "tracedrop: the run and its retry were not both rig faults on the lost block"
      diff <(tail -n +2 "$WORK/loopback.txt") <(tail -n +2 "$WORK/td.txt") ||
        fail "tracedrop: the points flown after the injection differ from the loopback rig"
      echo "tracedrop: point 0 stored as rig_fault ($fault); points 1-2 identical to the loopback rig"
      ;;
    clockskew)
      TRACE=0
      command -v unshare >/dev/null && unshare -T --monotonic 1 true 2>/dev/null ||
        { echo "clockskew: SKIPPED (no time namespaces: unshare -T)"; continue; }
      SCAS_WRAP=(unshare -T --fork --monotonic 5000)
      campaign attach "$WORK/ck.yaml"
      start_lab_rig ck
      SCAS_WRAP=()
      "$LAB" exec ws "$CLEARANCE" run "$WORK/ck.yaml" --db "$WORK/ck.db" > "$WORK/ck-run.log" 2>&1 &
      finish_run $! ck
      diff "$WORK/loopback.txt" "$WORK/ck.txt" || fail "clockskew: verdicts differ from the loopback rig"
      check_offsets "$WORK/loopback.db" 0 "clockskew: loopback rig (one clock)"
      check_offsets "$WORK/ck.db" 5000000000000 "clockskew: flight computer 5000 s ahead"
      echo "clockskew: verdicts bit-identical to the loopback rig with the flight computer's clock 5000 s ahead"
      ;;
    secure)
      TRACE=0
      bash "$SRC/deploy/security/make-pki.sh" "$WORK/pki" > /dev/null
      export CLEARRIG_LAB_DISCOVERY=peers  # a discovery server of its own would need an identity too
      PLANT_ARGS=(--security "$WORK/pki")
      campaign attach "$WORK/sec.yaml"
      "$LAB" exec plant "$PLANT" --domain "$DOMAIN" "${PLANT_ARGS[@]}" > "$WORK/sec-plant.log" 2>&1 & PIDS+=($!)
      "$LAB" exec fc "$SCAS" --domain "$DOMAIN" --security "$WORK/pki" > "$WORK/sec-scas.log" 2>&1 & PIDS+=($!)
      PLANT_ARGS=()
      # A stranger on the lab network (host rogue, its own namespace, the rig's addresses as its
      # peers) and one on the workstation: neither has a certificate, neither sees an endpoint.
      for h in rogue ws; do
        "$LAB" exec "$h" "$CLEARANCE" self-check --peers --domain "$DOMAIN" --wait 5 --json > "$WORK/sec-rogue-$h.json" 2> "$WORK/sec-rogue-$h.err" ||
          { cat "$WORK/sec-rogue-$h.err"; fail "secure: self-check --peers without an identity on $h"; }
        n_part="$({ grep -o '"guid_prefix"' "$WORK/sec-rogue-$h.json" || true; } | wc -l)"
        n_ep="$({ grep -o '"topic"' "$WORK/sec-rogue-$h.json" || true; } | wc -l)"
        [ "$n_ep" = 0 ] || { cat "$WORK/sec-rogue-$h.json"; fail "secure: a participant without a certificate on $h discovered $n_ep rig endpoints across the lab"; }
        [ "$n_part" -ge 2 ] || { cat "$WORK/sec-rogue-$h.json"; fail "secure: the participant on $h did not even see the rig's participants ($n_part): the check proves nothing"; }
      done
      # While the campaign flies, the stranger on host rogue writes actuator frames (full
      # deflection, guessed run ids), plant configurations and aborts, and reads sensor frames.
      INJECTOR="$(dirname "$CLEARANCE")/../../tests/security/rogue-injector"
      [ -x "$INJECTOR" ] || fail "secure: $INJECTOR not built"
      # The control: against a plain rig (another domain, same hosts) the same injector matches.
      CTL=$((DOMAIN + 1))
      "$LAB" exec plant "$PLANT" --domain "$CTL" > "$WORK/sec-ctl-plant.log" 2>&1 & ctl_plant=$!
      "$LAB" exec fc "$SCAS" --domain "$CTL" > "$WORK/sec-ctl-scas.log" 2>&1 & ctl_scas=$!
      PIDS+=($ctl_plant $ctl_scas)
      sleep 1
      "$LAB" exec rogue "$INJECTOR" --domain "$CTL" --seconds 4 > "$WORK/sec-ctl-inject.json" 2>&1 || true
      kill -TERM $ctl_plant $ctl_scas 2>/dev/null || true
      wait $ctl_plant $ctl_scas 2>/dev/null || true
      grep -q '"actuators_matched": [1-9]' "$WORK/sec-ctl-inject.json" ||
        { cat "$WORK/sec-ctl-inject.json"; fail "secure: control: the injector did not even match a plain rig: the check proves nothing"; }
      "$LAB" exec rogue "$INJECTOR" --domain "$DOMAIN" --seconds 15 > "$WORK/sec-inject.json" 2> "$WORK/sec-inject.err" &
      inject_pid=$!
      "$LAB" exec ws "$CLEARANCE" run "$WORK/sec.yaml" --db "$WORK/sec.db" --security "$WORK/pki" > "$WORK/sec-run.log" 2>&1 &
      finish_run $! sec
      wait "$inject_pid" || { cat "$WORK/sec-inject.err"; fail "secure: the injector on host rogue failed"; }
      grep -q '"actuators_matched": 0, "config_matched": 0, "control_matched": 0, "sensors_matched": 0,' "$WORK/sec-inject.json" ||
        { cat "$WORK/sec-inject.json"; fail "secure: the stranger's endpoints matched the secure rig"; }
      grep -q '"sensor_frames_read": 0}' "$WORK/sec-inject.json" || { cat "$WORK/sec-inject.json"; fail "secure: the stranger read sensor frames"; }
      written="$(sed -n 's/.*"written": \([0-9]*\).*/\1/p' "$WORK/sec-inject.json")"
      [ "${written:-0}" -gt 1000 ] || { cat "$WORK/sec-inject.json"; fail "secure: the injector wrote too little to prove anything"; }
      unset CLEARRIG_LAB_DISCOVERY
      diff "$WORK/loopback.txt" "$WORK/sec.txt" || fail "secure: verdicts across the secure lab differ from the loopback rig"
      grep -q "DDS-Security on" "$WORK/sec-plant.log" || fail "secure: rig-plant does not say it runs secure"
      echo "secure: the 3 points across the secure lab are bit-identical to the loopback rig; without a certificate (on host rogue and on ws): the rig's participants, 0 of their endpoints; $written samples injected from host rogue during the campaign, 0 matched, 0 sensor frames read"
      ;;
    *) fail "unknown case '$c'" ;;
  esac
done
echo "PASS"
