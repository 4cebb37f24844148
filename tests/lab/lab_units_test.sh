#!/usr/bin/env bash
# The systemd units and host env files of deploy/lab/ (docs/lab.md, "Lab deployment with
# systemd"). Every host is installed with deploy/lab/install-units.sh --root (into WORK, never
# /etc) and --prefix (a prefix whose build/ and deploy/ are this build and this source tree).
#
#   verify (no root; ctest lab_units_verify, label unit):
#     1. install-units.sh: each host installs its units and its env file, --dry-run writes
#        nothing, an unknown host exits 2 naming it;
#     2. the units' settings (env file, restart policy, stop timeout, the plant's real-time
#        limits) and that every ${VAR} of a host's units is set by the host's env file;
#     3. `systemd-analyze verify` of every installed unit (its env file and prefix substituted):
#        fails on a non-zero exit or any line about the units; checked first to catch an
#        unknown key and a missing program;
#     4. the programs of every ExecStart, expanded from the host's env file, are executable;
#     5. check-env.sh (every unit's ExecStartPre) passes each host's env and exits 2 naming
#        the variable for a malformed or missing value.
#   run (root; ctest lab_units_run, label lab): the namespace lab (deploy/lab/netns-lab.sh, name
#     crunitPID, subnet 10.77.77 as in the host files) and, on each host, the exact ExecStartPre
#     and ExecStart lines of its units expanded from its installed env file, with only that env
#     (env -i), as user nobody (the units' User=) with the units' LimitRTPRIO/LimitMEMLOCK when
#     this machine allows raising them: discovery server and clearance serve on ws, rig-plant on
#     plant, rig-scas on fc. Checks: each node logs the discovery server and interface of its env
#     file; the CPU affinity is CLEARRIG_CPU; a one-point campaign from ws (ws.env exported)
#     stores a verdict (not a rig fault); clearance serve answers on 127.0.0.1:CLEARRIG_HTTP_PORT
#     with it (the database chowned to the service user); the nodes and the discovery server
#     end within 1 s of SIGTERM, clearance serve within its TimeoutStopSec; a malformed CLEARRIG_LAB_INTERFACE makes
#     the node's own ExecStart exit 2 naming the variable. Tears its namespaces down (trap) and
#     fails if any is left.
# Exit 77 (SKIPPED) without systemd-analyze (verify) or root / namespaces / sqlite3 (run).
#   tests/lab/lab_units_test.sh verify|run CLEARANCE RIG_PLANT RIG_SCAS SOURCE_DIR WORK_DIR
set -euo pipefail
MODE="$1"; CLEARANCE="$2"; PLANT="$3"; SCAS="$4"; SRC="$5"; WORK="$6"
LAB="$SRC/deploy/lab/netns-lab.sh"
INSTALL="$SRC/deploy/lab/install-units.sh"
HOSTS=(plant fc ws)
T0=$(date +%s.%N)
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIPPED: $*"; exit 77; }
note() { echo "$*"; }

rm -rf "$WORK"; mkdir -p "$WORK"
# The prefix of the units: build/ is this build (the binaries' tree), deploy/ the source's.
BUILD="$(cd "$(dirname "$PLANT")/.." && pwd)"
[ "$BUILD/rig/rig-scas" -ef "$SCAS" ] && [ "$BUILD/clearance/cli/clearance" -ef "$CLEARANCE" ] ||
  fail "the binaries are not one build tree's build/rig/, build/clearance/cli/ ($PLANT, $SCAS, $CLEARANCE)"
PREFIX="$WORK/prefix"
mkdir -p "$PREFIX"; ln -s "$BUILD" "$PREFIX/build"; ln -s "$SRC/deploy" "$PREFIX/deploy"

# --- helpers -------------------------------------------------------------------------------
units_of() {  # HOST: the units install-units.sh installs on HOST (from its --dry-run)
  "$INSTALL" "$1" --dry-run --root "$WORK/none" 2>/dev/null | sed -n 's|^+ install -m 0644 .*/systemd/\(clearrig-[a-z-]*\.service\) .*|\1|p'
}
declare -A ENVV
env_load() {  # FILE [NAME=VALUE...]: ENVV = the file's settings (systemd's plain KEY=VALUE lines), then the overrides
  ENVV=()
  local line n=0
  while IFS= read -r line || [ -n "$line" ]; do
    n=$((n + 1))
    [[ "$line" =~ ^[[:space:]]*(#.*)?$ ]] && continue
    [[ "$line" =~ ^([A-Z_][A-Z0-9_]*)=([A-Za-z0-9_./:,-]*)$ ]] ||
      fail "$1:$n: not a plain KEY=VALUE line (no quotes, spaces or ';' in the shipped files): $line"
    ENVV[${BASH_REMATCH[1]}]="${BASH_REMATCH[2]}"
  done < "$1"
  shift
  local kv; for kv in "$@"; do ENVV[${kv%%=*}]="${kv#*=}"; done
}
env_args() {  # the loaded settings as NAME=VALUE words (for env -i)
  local k; for k in "${!ENVV[@]}"; do printf '%s\n' "$k=${ENVV[$k]}"; done
}
exec_line() {  # UNIT KEY: the value of the one KEY= line of UNIT
  local lines; lines="$(grep -c "^$2=" "$1" || true)"
  [ "$lines" = 1 ] || fail "$(basename "$1"): $lines $2= lines, expected 1"
  sed -n "s/^$2=//p" "$1"
}
CMD=()
expand() {  # LINE: CMD = its words with ${NAME} replaced from ENVV, as systemd does (unset: empty)
  local words w out re='^(.*)\$\{([A-Za-z_][A-Za-z0-9_]*)\}(.*)$'
  read -ra words <<< "$1"
  CMD=()
  for w in "${words[@]}"; do
    out=""
    while [[ "$w" =~ $re ]]; do
      out="${ENVV[${BASH_REMATCH[2]}]:-}${BASH_REMATCH[3]}$out"
      w="${BASH_REMATCH[1]}"
    done
    CMD+=("$w$out")
  done
}
vars_of() {  # UNIT: the ${NAME}s its Exec lines use
  grep -E '^Exec' "$1" | grep -o '\${[A-Za-z_][A-Za-z0-9_]*}' | tr -d '${}' | sort -u
}
install_host() {  # HOST DIR: install-units.sh HOST into DIR with the test prefix
  "$INSTALL" "$1" --root "$2" --prefix "$PREFIX" > "$2.log" 2>&1 || { cat "$2.log"; fail "install-units.sh $1 --root $2"; }
}

if [ "$MODE" = verify ]; then
  command -v systemd-analyze >/dev/null || skip "systemd-analyze is not installed"

  # 1. install-units.sh
  for h in "${HOSTS[@]}"; do
    install_host "$h" "$WORK/root-$h"
    root="$WORK/root-$h"
    [ -f "$root/etc/clearrig/clearrig.env" ] || fail "install-units.sh $h: no etc/clearrig/clearrig.env"
    grep -qx "CLEARRIG_PREFIX=$PREFIX" "$root/etc/clearrig/clearrig.env" || fail "install-units.sh $h --prefix: CLEARRIG_PREFIX not rewritten"
    diff <(grep -v '^CLEARRIG_PREFIX=' "$SRC/deploy/lab/hosts/$h.env") <(grep -v '^CLEARRIG_PREFIX=' "$root/etc/clearrig/clearrig.env") >/dev/null ||
      fail "install-units.sh $h changed more than CLEARRIG_PREFIX of hosts/$h.env"
    mapfile -t us < <(units_of "$h")
    [ ${#us[@]} -gt 0 ] || fail "install-units.sh $h --dry-run names no unit"
    for u in "${us[@]}"; do cmp -s "$SRC/deploy/lab/systemd/$u" "$root/etc/systemd/system/$u" || fail "install-units.sh $h: $u not installed"; done
    [ "$(ls "$root/etc/systemd/system" | wc -l)" = ${#us[@]} ] || fail "install-units.sh $h installed other units: $(ls "$root/etc/systemd/system")"
    if grep '^+ systemctl' "$root.log" | grep -qv daemon-reload; then fail "install-units.sh $h ran $(grep '^+ systemctl' "$root.log")"; fi
    "$INSTALL" "$h" --dry-run --root "$WORK/dry-$h" > "$WORK/dry-$h.log" 2>&1 || fail "install-units.sh $h --dry-run"
    [ ! -e "$WORK/dry-$h" ] || fail "install-units.sh $h --dry-run wrote $WORK/dry-$h"
  done
  set +e; "$INSTALL" moon --dry-run > "$WORK/unknown.log" 2>&1; rc=$?; set -e
  [ $rc = 2 ] && grep -q "unknown host 'moon'" "$WORK/unknown.log" || fail "install-units.sh moon: exit $rc, $(cat "$WORK/unknown.log")"
  [ "$(units_of plant)" = clearrig-rig-plant.service ] && [ "$(units_of fc)" = clearrig-rig-scas.service ] &&
    [ "$(units_of ws | tr '\n' ' ')" = "clearrig-discovery.service clearrig-serve.service " ] || fail "install-units.sh: host -> units is not plant: rig-plant, fc: rig-scas, ws: discovery, serve"
  note "install-units.sh: plant, fc, ws install their units and env file; --dry-run writes nothing; unknown host exits 2"

  # 2. settings of the units; every variable they use is set by the env file of a host that installs them
  for u in "$SRC"/deploy/lab/systemd/*.service; do
    n="$(basename "$u")"
    for want in 'EnvironmentFile=/etc/clearrig/clearrig.env' 'Restart=on-failure' 'RestartPreventExitStatus=2' 'User=clearrig'; do
      grep -qx "$want" "$u" || fail "$n: no '$want'"
    done
    grep -qE '^RestartSec=[0-9]+s?$' "$u" || fail "$n: no RestartSec="
    t="$(sed -n 's/^TimeoutStopSec=\([0-9]*\)s\{0,1\}$/\1/p' "$u")"
    [ -n "$t" ] && [ "$t" -ge 2 ] && [ "$t" -le 5 ] || fail "$n: TimeoutStopSec '$t' not 2-5 s (the nodes end within 1 s of SIGTERM)"
    grep -qE '^Exec.*(\\$|")' "$u" && fail "$n: an Exec line with a quote or a continuation (the test's expansion does not handle them)"
    grep -qE '^ExecStart=/usr/bin/taskset -c \$\{CLEARRIG_CPU\} |^ExecStart=/usr/bin/fast-discovery-server ' "$u" || fail "$n: ExecStart is neither taskset -c \${CLEARRIG_CPU} nor fast-discovery-server"
  done
  P="$SRC/deploy/lab/systemd/clearrig-rig-plant.service"
  grep -qx 'LimitRTPRIO=50' "$P" && grep -qx 'LimitMEMLOCK=infinity' "$P" || fail "rig-plant: no LimitRTPRIO=50 / LimitMEMLOCK=infinity"
  grep -q -- ' --rt' "$P" || fail "rig-plant: ExecStart without --rt"
  for h in "${HOSTS[@]}"; do
    env_load "$SRC/deploy/lab/hosts/$h.env"
    for u in $(units_of "$h"); do
      for v in $(vars_of "$SRC/deploy/lab/systemd/$u"); do
        [ -n "${ENVV[$v]:-}" ] || fail "hosts/$h.env does not set $v, used by $u"
      done
    done
  done
  note "units: env file, Restart=on-failure, RestartPreventExitStatus=2, TimeoutStopSec 2-5 s, plant RT limits; every \${VAR} set by its host's env file"

  # 3. systemd-analyze verify, on copies that read the installed env file and name the prefix
  analyze() {  # DIR: verify every unit of DIR; prints the lines about them; status 1 when any
    local out rc
    set +e; out="$(cd "$1" && SYSTEMD_LOG_COLOR=0 systemd-analyze verify ./*.service 2>&1)"; rc=$?; set -e
    printf '%s\n' "$out" > "$1.out"
    local ours; ours="$(printf '%s\n' "$out" | grep -E 'clearrig|\.service' || true)"
    [ -n "$out" ] && [ -z "$ours" ] && echo "note: systemd-analyze said (not about the units): $out"
    [ $rc = 0 ] && [ -z "$ours" ] && return 0
    echo "systemd-analyze verify exit $rc: ${ours:-$out}"; return 1
  }
  V="$WORK/verify"; mkdir -p "$V"
  for h in "${HOSTS[@]}"; do
    for u in $(units_of "$h"); do
      sed -e "s|^EnvironmentFile=.*|EnvironmentFile=$WORK/root-$h/etc/clearrig/clearrig.env|" \
          -e "s|\${CLEARRIG_PREFIX}|$PREFIX|g" "$WORK/root-$h/etc/systemd/system/$u" > "$V/$u"
    done
  done
  [ "$(ls "$V" | wc -l)" = 4 ] || fail "expected 4 units, have $(ls "$V")"
  # The check itself: an unknown key and a missing program must be caught.
  B="$WORK/verify-broken"; mkdir -p "$B"
  sed -e 's/^RestartSec=/RestartSek=/' "$V/clearrig-rig-scas.service" > "$B/clearrig-rig-scas.service"
  analyze "$B" > /dev/null && fail "systemd-analyze verify missed an unknown key (RestartSek=)"
  sed -e 's|^ExecStart=/usr/bin/taskset|ExecStart=/usr/bin/no-taskset|' "$V/clearrig-rig-scas.service" > "$B/clearrig-rig-scas.service"
  analyze "$B" > /dev/null && fail "systemd-analyze verify missed a missing program"
  analyze "$V" || fail "systemd-analyze verify of the units"
  note "systemd-analyze verify: 4 units clean (and it flags an unknown key and a missing program)"

  # 4. the programs the ExecStart lines run, expanded from each host's installed env file
  for h in "${HOSTS[@]}"; do
    env_load "$WORK/root-$h/etc/clearrig/clearrig.env"
    for u in $(units_of "$h"); do
      for key in ExecStartPre ExecStart; do
        expand "$(exec_line "$WORK/root-$h/etc/systemd/system/$u" $key)"
        [ -x "${CMD[0]}" ] || fail "$h $u $key: ${CMD[0]} is not executable"
        if [ "${CMD[0]}" = /usr/bin/taskset ]; then [ -x "${CMD[3]}" ] || fail "$h $u: ${CMD[3]} is not executable"; fi
        if [ "${CMD[0]}" = /bin/bash ]; then [ -f "${CMD[1]}" ] || fail "$h $u: no ${CMD[1]}"; fi
      done
    done
  done
  note "ExecStart/ExecStartPre programs of every host's units exist (prefix $PREFIX)"

  # 5. check-env.sh: each host's env passes; a bad or missing value exits 2 naming the variable
  pre() {  # HOST UNIT [NAME=VALUE...]: the unit's ExecStartPre with the host's env (and overrides); sets RC, OUT
    local h="$1" u="$2"; shift 2
    env_load "$WORK/root-$h/etc/clearrig/clearrig.env" "$@"
    expand "$(exec_line "$WORK/root-$h/etc/systemd/system/$u" ExecStartPre)"
    mapfile -t e < <(env_args)
    set +e; OUT="$(env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin "${e[@]}" "${CMD[@]}" 2>&1)"; RC=$?; set -e
  }
  expect_bad() {  # HOST UNIT VAR NAME=VALUE...
    local h="$1" u="$2" var="$3"; shift 3
    pre "$h" "$u" "$@"
    [ "$RC" = 2 ] && [[ "$OUT" == *"$var"* ]] || fail "$u with $*: exit $RC, '$OUT' (expected exit 2 naming $var)"
  }
  for h in "${HOSTS[@]}"; do
    for u in $(units_of "$h"); do pre "$h" "$u"; [ "$RC" = 0 ] || fail "$h $u: ExecStartPre on hosts/$h.env: exit $RC, $OUT"; done
  done
  expect_bad plant clearrig-rig-plant.service CLEARRIG_LAB_INTERFACE CLEARRIG_LAB_INTERFACE=10.0.0.300
  expect_bad plant clearrig-rig-plant.service CLEARRIG_DOMAIN CLEARRIG_DOMAIN=seven
  expect_bad plant clearrig-rig-plant.service CLEARRIG_CPU CLEARRIG_CPU=4096
  expect_bad plant clearrig-rig-plant.service CLEARRIG_DISCOVERY_SERVER CLEARRIG_DISCOVERY_SERVER=10.77.77.3
  expect_bad fc clearrig-rig-scas.service CLEARRIG_DISCOVERY_SERVER CLEARRIG_DISCOVERY_SERVER=
  expect_bad fc clearrig-rig-scas.service CLEARRIG_LAB_PEERS CLEARRIG_DISCOVERY_SERVER= CLEARRIG_LAB_PEERS=10.77.77.1,10.77.77.333
  mkdir -p "$WORK/nobuild"; ln -s "$SRC/deploy" "$WORK/nobuild/deploy"
  expect_bad fc clearrig-rig-scas.service CLEARRIG_PREFIX "CLEARRIG_PREFIX=$WORK/nobuild"
  # A prefix without even deploy/: the ExecStartPre program itself is missing (bash exits 127).
  pre fc clearrig-rig-scas.service CLEARRIG_PREFIX=/nonexistent
  [ "$RC" != 0 ] && [[ "$OUT" == *"/nonexistent/deploy/lab/check-env.sh"* ]] || fail "CLEARRIG_PREFIX=/nonexistent: exit $RC, '$OUT'"
  expect_bad ws clearrig-discovery.service CLEARRIG_LAB_INTERFACE CLEARRIG_LAB_INTERFACE=10.0.0.300
  expect_bad ws clearrig-discovery.service CLEARRIG_DISCOVERY_PORT CLEARRIG_DISCOVERY_PORT=0
  expect_bad ws clearrig-serve.service CLEARRIG_HTTP_PORT CLEARRIG_HTTP_PORT=80800
  expect_bad ws clearrig-serve.service CLEARRIG_DB CLEARRIG_DB=lab.db
  note "check-env.sh: every host's env passes; 11 malformed or missing values exit 2 naming the variable, a prefix without deploy/ fails naming the path"
  awk -v a="$T0" -v b="$(date +%s.%N)" 'BEGIN { printf "PASS (%.1f s)\n", b - a }'
  exit 0
fi

[ "$MODE" = run ] || fail "mode '$MODE' (verify or run)"
[ "$(id -u)" = 0 ] || skip "needs root (CAP_NET_ADMIN) to create network namespaces"
command -v sqlite3 >/dev/null || skip "sqlite3 is not installed"
command -v curl >/dev/null || skip "curl is not installed"
command -v fast-discovery-server >/dev/null || skip "fast-discovery-server (fastdds-tools) is not installed"

export CLEARRIG_LAB_NAME="crunit$$"
export CLEARRIG_LAB_SUBNET=10.77.77   # the addresses of the host files, inside the namespaces only
NS_PREFIX="$CLEARRIG_LAB_NAME-"
# A DDS domain of its own (the rig's lock-file convention), in place of the host files' 7.
exec 9>/dev/null
DOMAIN=""
for d in $(seq 220 232); do
  exec 9>"/tmp/clearrig-dds-domain-$d.lock"
  if flock -n 9; then DOMAIN=$d; break; fi
done
[ -n "$DOMAIN" ] || fail "no free DDS domain in 220-232"

PIDS=()
cleanup() {
  local rc=$?
  for p in "${PIDS[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 0.3
  for p in "${PIDS[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  "$LAB" down >/dev/null 2>&1 || true
  local left; left="$(ip netns list 2>/dev/null | awk '{print $1}' | grep "^$NS_PREFIX" || true)"
  if [ -n "$left" ]; then echo "FAIL: namespaces left after teardown: $left" >&2; exit 1; fi
  exit $rc
}
trap cleanup EXIT
"$LAB" up > "$WORK/lab.log" 2>&1 || { rc=$?; cat "$WORK/lab.log"; [ $rc = 77 ] && skip "cannot create namespaces"; fail "netns-lab.sh up"; }

for h in "${HOSTS[@]}"; do
  install_host "$h" "$WORK/root-$h"
  # What a site edits in its env file: here the domain, and ws's database (the campaign's below).
  sed -i "s/^CLEARRIG_DOMAIN=.*/CLEARRIG_DOMAIN=$DOMAIN/" "$WORK/root-$h/etc/clearrig/clearrig.env"
done
sed -i "s|^CLEARRIG_DB=.*|CLEARRIG_DB=$WORK/db/lab.db|" "$WORK/root-ws/etc/clearrig/clearrig.env"
mkdir -p "$WORK/db"

# The units' User= and Limit*: user nobody, and the limits when root may raise them here.
NOBODY=(setpriv --reuid=65534 --regid=65534 --clear-groups --)
RT_OK=0
if prlimit --rtprio=50:50 --memlock=unlimited:unlimited -- "${NOBODY[@]}" chrt -f 50 true 2>/dev/null; then RT_OK=1; fi
limits_of() {  # UNIT: prlimit words for its LimitRTPRIO/LimitMEMLOCK (none when they cannot be raised here)
  local r m; r="$(sed -n 's/^LimitRTPRIO=//p' "$1")"; m="$(sed -n 's/^LimitMEMLOCK=//p' "$1")"
  [ -n "$r$m" ] && [ "$RT_OK" = 1 ] || return 0
  [ "$m" = infinity ] && m=unlimited
  echo prlimit ${r:+--rtprio=$r:$r} ${m:+--memlock=$m:$m} --
}
declare -A LOG_OF PID_OF
start_unit() {  # HOST UNIT [NAME=VALUE...]: its ExecStartPre, then its ExecStart in the background
  local h="$1" u="$2"; shift 2
  local file="$WORK/root-$h/etc/systemd/system/$u" tag="$h-${u%.service}"
  env_load "$WORK/root-$h/etc/clearrig/clearrig.env" "$@"
  mapfile -t e < <(env_args)
  local lim; lim="$(limits_of "$file")"
  expand "$(exec_line "$file" ExecStartPre)"
  ip netns exec "$NS_PREFIX$h" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin "${e[@]}" $lim "${NOBODY[@]}" "${CMD[@]}" > "$WORK/$tag.pre.log" 2>&1 ||
    { cat "$WORK/$tag.pre.log"; fail "$h $u: ExecStartPre failed"; }
  expand "$(exec_line "$file" ExecStart)"
  echo "$h: ${CMD[*]}" >> "$WORK/commands.txt"
  ip netns exec "$NS_PREFIX$h" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin "${e[@]}" $lim "${NOBODY[@]}" "${CMD[@]}" > "$WORK/$tag.log" 2>&1 &
  PIDS+=($!); PID_OF[$tag]=$!; LOG_OF[$tag]="$WORK/$tag.log"
}
wait_for() {  # PATTERN FILE SECONDS
  local i
  for i in $(seq $(( $3 * 10 ))); do grep -q -- "$1" "$2" 2>/dev/null && return 0; sleep 0.1; done
  cat "$2" >&2; fail "no '$1' in $2 within $3 s"
}
stop_within() {  # TAG SECONDS: SIGTERM, gone within SECONDS; prints the time
  local tag="$1" p="${PID_OF[$1]}" t0 t1 i
  kill -0 "$p" 2>/dev/null || { cat "${LOG_OF[$tag]}"; fail "$tag exited before SIGTERM"; }
  t0=$(date +%s.%N); kill -TERM "$p"
  for i in $(seq $(( $2 * 50 ))); do kill -0 "$p" 2>/dev/null || break; sleep 0.02; done
  t1=$(date +%s.%N)
  kill -0 "$p" 2>/dev/null && { kill -KILL "$p"; fail "$tag still running $2 s after SIGTERM"; }
  awk -v a="$t0" -v b="$t1" -v s="$2" 'BEGIN { exit !(b - a <= s) }' || fail "$tag took longer than $2 s after SIGTERM"
  set +e; wait "$p"; local rc=$?; set -e
  [ $rc = 0 ] || [ $rc = 143 ] || { cat "${LOG_OF[$tag]}"; fail "$tag exited $rc after SIGTERM"; }
  awk -v a="$t0" -v b="$t1" -v t="$tag" -v r="$rc" 'BEGIN { printf "%s: exit %d %.2f s after SIGTERM\n", t, r, b - a }'
}

start_unit ws clearrig-discovery.service
wait_for "UDPv4:\[10.77.77.3\]:11811" "${LOG_OF[ws-clearrig-discovery]}" 10
start_unit plant clearrig-rig-plant.service
start_unit fc clearrig-rig-scas.service
# Each node logs the discovery mode and the interface of its host's env file.
wait_for "rig-plant: DDS discovery server 10.77.77.3:11811 (id 0), interface 10.77.77.1 " "${LOG_OF[plant-clearrig-rig-plant]}" 10
wait_for "rig-scas: DDS discovery server 10.77.77.3:11811 (id 0), interface 10.77.77.2 " "${LOG_OF[fc-clearrig-rig-scas]}" 10
grep -h 'DDS discovery server' "${LOG_OF[plant-clearrig-rig-plant]}" "${LOG_OF[fc-clearrig-rig-scas]}"
wait_for "realtime: SCHED_FIFO" "${LOG_OF[plant-clearrig-rig-plant]}" 10
rt_line="$(grep 'realtime:' "${LOG_OF[plant-clearrig-rig-plant]}")"
if [ "$RT_OK" = 1 ]; then
  [[ "$rt_line" == *"SCHED_FIFO on, mlockall on"* ]] || fail "rig-plant as nobody with LimitRTPRIO=50/LimitMEMLOCK=infinity: $rt_line"
  note "rig-plant as nobody with the unit's limits: $rt_line"
else
  note "rig-plant: $rt_line (this machine does not let root raise RLIMIT_RTPRIO, so the unit's limits are not applied here)"
fi
for tag in plant-clearrig-rig-plant fc-clearrig-rig-scas; do
  p="${PID_OF[$tag]}"
  cpus="$(sed -n 's/^Cpus_allowed_list:[[:space:]]*//p' "/proc/$p/status")"
  want="$(sed -n 's/^CLEARRIG_CPU=//p' "$WORK/root-${tag%%-*}/etc/clearrig/clearrig.env")"
  [ "$cpus" = "$want" ] || fail "$tag runs on CPUs '$cpus', CLEARRIG_CPU is '$want'"
  [ "$(awk '/^Uid:/ {print $2}' "/proc/$p/status")" = 65534 ] || fail "$tag is not running as nobody"
  note "$tag: pid $p ($(cat /proc/$p/comm)), CPUs $cpus, uid nobody"
done

# A one-point campaign from the workstation, with ws.env exported (as docs/lab.md says).
cat > "$WORK/one.yaml" <<EOF
campaign: lab-units
description: One point flown on the rig of the systemd units' command lines (tests/lab/lab_units_test.sh).
seed: 2026
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - {name: pitch_step, type: step_response, amplitude_rad: 0.05, duration_s: 10, dt_s: 0.02, overshoot_pct: 70, settling_time_s: 30}
stages:
  - name: hil_one
    method: hil
    points: named
    named:
      - {tilt_deg: 0}
    manoeuvres:
      - pitch_step
rig:
  mode: attach
  domain: $DOMAIN
  step: lockstep
  plant_rate_hz: 200
  start_s: 0.5
EOF
env_load "$WORK/root-ws/etc/clearrig/clearrig.env"
mapfile -t e < <(env_args)
t_run=$(date +%s.%N)
set +e
timeout 60 ip netns exec "${NS_PREFIX}ws" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin "${e[@]}" \
  "$CLEARANCE" run "$WORK/one.yaml" --db "$WORK/db/lab.db" --quiet > "$WORK/run.log" 2>&1
rc=$?
set -e
[ $rc = 0 ] || { tail -20 "$WORK/run.log" "${LOG_OF[@]}"; fail "the campaign from ws: exit $rc"; }
grep -q 'rig driver: DDS discovery server 10.77.77.3:11811 (id 0), interface 10.77.77.3' "$WORK/run.log" ||
  { cat "$WORK/run.log"; fail "clearance run on ws does not log ws.env's discovery server and interface"; }
stored="$(sqlite3 "$WORK/db/lab.db" "SELECT point_index || '|' || verdict || '|' || printf('%.6g', margin) FROM hil_runs")"
[ "$(echo "$stored" | wc -l)" = 1 ] && [[ "$stored" =~ ^0\|(pass|fail)\| ]] || fail "the campaign stored '$stored', expected one pass/fail point"
awk -v a="$t_run" -v b="$(date +%s.%N)" -v s="$stored" 'BEGIN { printf "campaign from ws: point|verdict|margin %s (%.1f s)\n", s, b - a }'

# clearance serve (its unit's command, CLEARRIG_DB the campaign's database) answers on loopback.
# The database and its directory must be the service user's: SQLite (WAL) writes beside it
# even for reading ("attempt to write a readonly database" otherwise).
chown -R 65534:65534 "$WORK/db"
start_unit ws clearrig-serve.service
port="$(sed -n 's/^CLEARRIG_HTTP_PORT=//p' "$WORK/root-ws/etc/clearrig/clearrig.env")"
wait_for "serving http://127.0.0.1:$port" "${LOG_OF[ws-clearrig-serve]}" 10
ip netns exec "${NS_PREFIX}ws" curl -sf --max-time 5 "http://127.0.0.1:$port/api/v1/campaigns" > "$WORK/campaigns.json" ||
  { cat "${LOG_OF[ws-clearrig-serve]}"; fail "clearance serve: GET /api/v1/campaigns"; }
grep -q '"lab-units"' "$WORK/campaigns.json" || fail "clearance serve does not list the campaign: $(head -c 300 "$WORK/campaigns.json")"
note "clearance serve (as nobody): /api/v1/campaigns on 127.0.0.1:$port lists lab-units"

# SIGTERM: the nodes and the discovery server end within 1 s (docs/icd.md); clearance serve
# (not bound by that contract) within its unit's TimeoutStopSec.
stop_within ws-clearrig-serve "$(sed -n 's/^TimeoutStopSec=\([0-9]*\)s\{0,1\}$/\1/p' "$WORK/root-ws/etc/systemd/system/clearrig-serve.service")"
for tag in plant-clearrig-rig-plant fc-clearrig-rig-scas ws-clearrig-discovery; do stop_within "$tag" 1; done
PIDS=()

# A malformed value: the node's own ExecStart (no ExecStartPre) exits 2 naming the variable.
bad_start() {  # HOST UNIT VAR NAME=VALUE: ExecStart exits 2 within 5 s naming VAR
  local h="$1" u="$2" var="$3"; shift 3
  local file="$WORK/root-$h/etc/systemd/system/$u"
  env_load "$WORK/root-$h/etc/clearrig/clearrig.env" "$@"
  mapfile -t e < <(env_args)
  expand "$(exec_line "$file" ExecStart)"
  set +e
  out="$(timeout 5 ip netns exec "$NS_PREFIX$h" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin "${e[@]}" "${NOBODY[@]}" "${CMD[@]}" 2>&1)"
  local rc=$?
  set -e
  [ $rc = 2 ] && [[ "$out" == *"$var"* ]] || fail "$u ExecStart with $*: exit $rc, '$out' (expected exit 2 naming $var)"
  echo "$u with $*: exit 2: $out"
}
bad_start plant clearrig-rig-plant.service CLEARRIG_LAB_INTERFACE CLEARRIG_LAB_INTERFACE=10.0.0.300
bad_start fc clearrig-rig-scas.service CLEARRIG_LAB_INTERFACE CLEARRIG_LAB_INTERFACE=10.0.0.300
bad_start fc clearrig-rig-scas.service CLEARRIG_DISCOVERY_SERVER CLEARRIG_DISCOVERY_SERVER=10.77.77.3:99999

awk -v a="$T0" -v b="$(date +%s.%N)" 'BEGIN { printf "PASS (%.1f s)\n", b - a }'
