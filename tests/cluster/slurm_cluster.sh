#!/usr/bin/env bash
# A real, throw-away Slurm cluster (Debian 12 slurm-wlm 22.05 + munge) inside network namespaces,
# for tests that submit job arrays to it. Nothing is added to this machine's own network and no
# systemd unit is used: everything lives in DIR and in namespaces named PREFIX-*.
#
#   slurm_cluster.sh up DIR            create DIR (if needed), start the cluster, wait until both
#                                      nodes are idle (bounded), print a one-line summary
#   slurm_cluster.sh down DIR          stop every daemon of DIR, remove the namespaces (idempotent)
#   slurm_cluster.sh status DIR        daemons, namespaces, sinfo
#   slurm_cluster.sh exec DIR HOST CMD...  run CMD in HOST's namespace (ctl, node1, node2) with
#                                      SLURM_CONF=DIR/slurm.conf; clients (sbatch, squeue, scancel,
#                                      scontrol, sinfo) belong on `ctl`
#   slurm_cluster.sh addr DIR HOST     print HOST's address
#   slurm_cluster.sh env DIR           print the client environment (SLURM_CONF=...)
#
# What `up` creates:
#   namespaces PREFIX-br (bridge br0), PREFIX-ctl (SUBNET.1, slurmctld -D), PREFIX-node1
#   (SUBNET.11, slurmd -D -N node1), PREFIX-node2 (SUBNET.12, slurmd -D -N node2); veth pairs made
#   inside PREFIX-br, one end moved to each host (as deploy/lab/netns-lab.sh does); multicast and
#   IPv6 off in every namespace.
#   Each daemon also gets its own UTS namespace whose hostname is ctl / node1 / node2, so
#   slurmctld accepts SlurmctldHost=ctl and `hostname` in a job names its node.
#   DIR/munge.key (1024 random bytes, 0400), munged in the root namespace (a pathname unix socket
#   is reachable from every network namespace; checked by `up`), DIR/slurm.conf, DIR/state,
#   DIR/spool/<node>, DIR/log/*.log, DIR/run/*.pid, and a watchdog that runs `down` after
#   CLEARRIG_SLURM_TTL seconds (default 1800) in case the caller dies without calling `down`.
#
# Environment (read by `up`; the other commands take prefix and subnet from DIR/cluster.env):
#   CLEARRIG_SLURM_NAME (namespace prefix, default "crslurm"; one cluster per prefix),
#   CLEARRIG_SLURM_SUBNET (first three octets, default 10.78.78), CLEARRIG_SLURM_TTL (watchdog
#   seconds, default 1800, 0 = none), CLEARRIG_SLURM_UP_TIMEOUT (seconds `up` waits for idle
#   nodes, default 60), CLEARRIG_SLURM_CPUS (CPUs per node, default 2: 4 tasks at once),
#   CLEARRIG_SLURM_CRED_EXPIRE (AuthInfo cred_expire, default 5).
# Exit codes: 0 ok; 77 cannot run here (not root / no CAP_NET_ADMIN / slurm-wlm or munge missing:
#   apt-get install -y --no-install-recommends slurm-wlm munge); 1 failure (`up` tears down what it
#   started and prints the log tails); 2 usage.
#
# Findings (22.05.8 on Debian 12):
#   * munge: `AuthInfo=socket=DIR/munge.sock` is honoured by auth/munge and cred/munge in the
#     daemons and in every client, so no MUNGE_SOCKET-style variable is needed. munged (no
#     --force needed) requires execute permission for all on every directory above its socket,
#     so `up` does chmod go+x DIR (a mktemp -d is 0700); /tmp (1777) is fine; the key is 0400,
#     owned by root; its seed file lives in DIR/munge (0700).
#   * AuthInfo cred_expire (default 120 s) is also the time a requeued job is held
#     (Reason=BeginTime) before it may start again; set to CLEARRIG_SLURM_CRED_EXPIRE (default 5),
#     a requeued task reruns ~6 s after the requeue.
#   * The daemons are entered with `nsenter --net=/run/netns/...`, not `ip netns exec`: the latter
#     remounts /sys, hiding /sys/fs/cgroup, and slurmd 22.05 then refuses to start ("Unable to
#     initialize cgroup plugin") even with proctrack/linuxproc + task/none.
#   * proctrack/linuxproc loses a job's children once the batch shell is gone (a `sleep` survived
#     `scancel --batch --signal=KILL`); `down` SIGKILLs every process left in the namespaces.
#   * This machine's pid 1 reaps orphans late: stopped daemons linger as zombies for a while
#     (`down` treats a zombie as gone).
#   * Requeue: RequeueExit=137 requeues a task whose script exits 137; `scancel --signal=KILL J_T`
#     CANCELS (no requeue). The recipe and its evidence: slurm_smoke_test.sh's header.
#   * `sinfo`, `squeue`, `scontrol show job` work; `sacct` does not (no accounting).
set -euo pipefail

NAME="${CLEARRIG_SLURM_NAME:-crslurm}"
SUBNET="${CLEARRIG_SLURM_SUBNET:-10.78.78}"
TTL="${CLEARRIG_SLURM_TTL:-1800}"
UP_TIMEOUT="${CLEARRIG_SLURM_UP_TIMEOUT:-60}"
CRED_EXPIRE="${CLEARRIG_SLURM_CRED_EXPIRE:-5}"
CPUS="${CLEARRIG_SLURM_CPUS:-2}"
HOSTS=(ctl node1 node2)
NODES=(node1 node2)
BR="${NAME}-br"
SELF="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/$(basename "${BASH_SOURCE[0]}")"

die() { echo "slurm_cluster: $*" >&2; exit 2; }
skip() { echo "slurm_cluster: SKIP: $*" >&2; exit 77; }
ns() { echo "${NAME}-$1"; }
index() {
  case "$1" in ctl) echo 1 ;; node1) echo 11 ;; node2) echo 12 ;; *) die "unknown host '$1' (ctl, node1, node2)" ;; esac
}
addr() { echo "${SUBNET}.$(index "$1")"; }
exists() { ip netns list 2>/dev/null | awk '{print $1}' | grep -qx "$1"; }
absdir() { mkdir -p "$1" && (cd "$1" && pwd); }

# The client environment: slurm.conf carries the munge socket (AuthInfo=socket=...).
client_env() { echo "SLURM_CONF=$D/slurm.conf"; }

# Run "$@" in HOST's namespace with the client environment, inheriting this shell's stdio.
# nsenter, not `ip netns exec`: the latter remounts /sys, hiding /sys/fs/cgroup, and slurmd 22.05
# refuses to start without it ("Unable to initialize cgroup plugin") even with task/none.
in_ns() {
  local h="$1"; shift
  nsenter --net="/run/netns/$(ns "$h")" env "$(client_env)" "$@"
}

write_conf() {
  cat >"$D/slurm.conf" <<EOF
# Generated by tests/cluster/slurm_cluster.sh for $D
ClusterName=${NAME}
SlurmctldHost=ctl($(addr ctl))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$D/munge.sock,cred_expire=${CRED_EXPIRE}
SlurmUser=root
SlurmdUser=root
SlurmctldPort=6817
SlurmdPort=6818
StateSaveLocation=$D/state
SlurmdSpoolDir=$D/spool/%n
SlurmctldPidFile=$D/run/slurmctld.pid
SlurmdPidFile=$D/run/slurmd-%n.pid
SlurmctldLogFile=$D/log/slurmctld.log
SlurmdLogFile=$D/log/slurmd-%n.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
SwitchType=switch/none
ReturnToService=2
JobRequeue=1
RequeueExit=137
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
MailProg=/bin/true
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1,sched_interval=2
SlurmdParameters=config_overrides
KillWait=2
MinJobAge=600
InactiveLimit=0
Waittime=0
SlurmctldTimeout=30
SlurmdTimeout=30
MessageTimeout=10
Licenses=rig:1
NodeName=node1 NodeAddr=$(addr node1) CPUs=${CPUS} RealMemory=256 State=UNKNOWN
NodeName=node2 NodeAddr=$(addr node2) CPUs=${CPUS} RealMemory=256 State=UNKNOWN
PartitionName=rig Default=YES Nodes=node[1-2] MaxTime=INFINITE State=UP OverSubscribe=NO
EOF
}

# Start "$@" detached (own session, stdio on files) with its pid in $1.pid; $1 names it.
spawn() {
  local name="$1"; shift
  setsid "$@" </dev/null >>"$D/log/$name.out" 2>&1 &
  echo $! >"$D/run/$name.spawn"
}

# IPv6 off in a namespace (no link-local addresses, no neighbour discovery multicast).
no_ipv6() {
  nsenter --net="/run/netns/$1" sh -c 'for f in /proc/sys/net/ipv6/conf/all/disable_ipv6 /proc/sys/net/ipv6/conf/default/disable_ipv6; do [ -w "$f" ] && echo 1 >"$f"; done; true'
}

net_up() {
  if ! ip netns add "$BR" 2>/dev/null; then
    if exists "$BR"; then echo "slurm_cluster: namespaces '$NAME-*' already exist (another cluster? set CLEARRIG_SLURM_NAME, or down it)" >&2; exit 1; fi
    skip "cannot create network namespaces (needs root / CAP_NET_ADMIN)"
  fi
  echo "$NAME" >"$D/run/netns"
  printf 'NAME=%s\nSUBNET=%s\n' "$NAME" "$SUBNET" >"$D/cluster.env"
  no_ipv6 "$BR"
  ip -n "$BR" link set lo up
  ip -n "$BR" link add br0 type bridge
  ip -n "$BR" link set br0 mtu 1500 multicast off up
  for h in "${HOSTS[@]}"; do
    local n; n="$(ns "$h")"
    ip netns add "$n"
    no_ipv6 "$n"
    ip -n "$n" link set lo up
    ip -n "$BR" link add "to-$h" type veth peer name slurm0 netns "$n"
    ip -n "$BR" link set "to-$h" master br0 mtu 1500 multicast off up
    ip -n "$n" link set slurm0 mtu 1500 multicast off up
    ip -n "$n" addr add "$(addr "$h")/24" dev slurm0
  done
}

# Wait (bounded) until "$@" succeeds; $1 = seconds.
wait_for() {
  local t="$1"; shift
  local end=$(( $(date +%s) + t ))
  until "$@" >/dev/null 2>&1; do
    [ "$(date +%s)" -lt "$end" ] || return 1
    sleep 0.3
  done
}

nodes_idle() {
  local f
  for f in "$D"/run/slurm*.spawn; do
    alive "$(cat "$f")" || fail_up "$(basename "$f" .spawn) exited"
  done
  local out; out="$(in_ns ctl timeout 10 sinfo -h -N -p rig -o '%N %t' 2>/dev/null)" || return 1
  [ "$(echo "$out" | grep -c ' idle$')" -eq "${#NODES[@]}" ]
}

fail_up() {
  echo "slurm_cluster: up failed: $*" >&2
  for f in "$D"/log/*.log "$D"/log/*.out; do
    [ -s "$f" ] || continue
    echo "--- $f (tail)" >&2; tail -n 15 "$f" >&2
  done
  down_all >/dev/null 2>&1 || true
  exit 1
}

up() {
  [ "$(id -u)" -eq 0 ] || skip "needs root (network namespaces, slurmd as root)"
  for b in slurmctld slurmd munged sbatch sinfo; do
    command -v "$b" >/dev/null 2>&1 || [ -x "/usr/sbin/$b" ] || skip "'$b' not installed (apt-get install -y --no-install-recommends slurm-wlm munge)"
  done
  command -v unshare >/dev/null 2>&1 || skip "'unshare' (util-linux) not installed"
  if [ -f "$D/run/netns" ]; then echo "slurm_cluster: $D is already up (down it first)" >&2; exit 1; fi
  local t0; t0="$(date +%s.%N)"
  mkdir -p "$D/state" "$D/log" "$D/run" "$D/spool/node1" "$D/spool/node2" "$D/munge"
  chmod 0700 "$D/munge"
  # munged wants execute permission for all on every directory above its socket ("Socket is
  # inaccessible: execute permissions for all required"); mktemp -d makes 0700: add o+x only.
  chmod go+x "$D"
  net_up
  trap 'fail_up "interrupted or a command failed (line $LINENO)"' ERR INT TERM

  # munge: key, daemon in the root namespace (pathname socket: reachable from every netns).
  if [ ! -f "$D/munge.key" ]; then
    dd if=/dev/urandom of="$D/munge.key" bs=1 count=1024 status=none
  fi
  chmod 0400 "$D/munge.key"
  munged --socket="$D/munge.sock" --key-file="$D/munge.key" --pid-file="$D/run/munged.pid" \
    --log-file="$D/log/munged.log" --seed-file="$D/munge/munged.seed" --num-threads=2 \
    </dev/null >>"$D/log/munged.out" 2>&1 || fail_up "munged did not start"
  wait_for 10 test -S "$D/munge.sock" || fail_up "no munge socket"
  # A credential made in one namespace must decode in another.
  in_ns node1 munge -S "$D/munge.sock" -n </dev/null | in_ns ctl unmunge -S "$D/munge.sock" >/dev/null \
    || fail_up "munge credential does not cross namespaces"

  write_conf
  spawn slurmctld nsenter --net="/run/netns/$(ns ctl)" unshare --uts sh -c \
    "hostname ctl && exec slurmctld -D -i -f '$D/slurm.conf'"
  wait_for 30 in_ns ctl timeout 5 scontrol ping || fail_up "slurmctld does not answer"
  for n in "${NODES[@]}"; do
    spawn "slurmd-$n" nsenter --net="/run/netns/$(ns "$n")" unshare --uts sh -c \
      "hostname $n && exec slurmd -D -N $n -f '$D/slurm.conf'"
  done

  if [ "$TTL" != 0 ]; then
    # Watchdog: down the cluster after TTL seconds if nobody did (own session; `down` kills it).
    setsid env CLEARRIG_SLURM_WATCHDOG=1 CLEARRIG_SLURM_NAME="$NAME" bash -c \
      "sleep '$TTL' & echo \$! >'$D/run/watchdog.sleep'; wait; exec '$SELF' down '$D'" \
      </dev/null >>"$D/log/watchdog.out" 2>&1 &
    echo $! >"$D/run/watchdog.pid"
  fi

  local end=$(( $(date +%s) + UP_TIMEOUT ))
  until nodes_idle; do
    [ "$(date +%s)" -lt "$end" ] || break
    sleep 0.3
  done
  nodes_idle || fail_up "nodes not idle after ${UP_TIMEOUT}s: $(in_ns ctl timeout 5 sinfo -h -N -o '%N %t' 2>&1 | tr '\n' ' ')"
  trap - ERR INT TERM
  local t1; t1="$(date +%s.%N)"
  printf 'slurm_cluster: %s up in %.1fs: ctl %s, node1 %s, node2 %s idle; partition rig; SLURM_CONF=%s; clients: %s exec %s ctl CMD\n' \
    "$NAME" "$(awk -v a="$t0" -v b="$t1" 'BEGIN{print b-a}')" "$(addr ctl)" "$(addr node1)" "$(addr node2)" "$D/slurm.conf" "$SELF" "$D"
}

# A pid that still runs (a zombie does not: this machine's pid 1 reaps orphans late).
alive() { [ -n "$1" ] && kill -0 "$1" 2>/dev/null && [ "$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null)" != Z ]; }

# Kill a pid and wait (bounded) for it to go.
stop_pid() {
  local pid="$1" sig="${2:-TERM}"
  alive "$pid" || return 0
  kill -"$sig" "$pid" 2>/dev/null || true
  local i
  for i in $(seq 1 30); do alive "$pid" || return 0; sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null || true
}

pidfile() { [ -f "$1" ] && cat "$1" 2>/dev/null || true; }

down_all() {
  local any=0 n pid
  # Daemons first (TERM, then KILL), then whatever is left in the namespaces (job processes).
  for n in "${NODES[@]}"; do
    pid="$(pidfile "$D/run/slurmd-$n.pid")"; [ -n "$pid" ] && { stop_pid "$pid"; any=1; }
  done
  pid="$(pidfile "$D/run/slurmctld.pid")"; [ -n "$pid" ] && { stop_pid "$pid"; any=1; }
  for h in "${HOSTS[@]}" br; do
    n="$(ns "$h")"
    if exists "$n"; then
      for pid in $(ip netns pids "$n" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
      ip netns del "$n" 2>/dev/null || true
      any=1
    fi
  done
  # The spawners (setsid'd ip netns exec / unshare) are gone with their children; make sure.
  for f in "$D"/run/*.spawn; do [ -f "$f" ] && stop_pid "$(cat "$f")" KILL; done
  pid="$(pidfile "$D/run/munged.pid")"; [ -n "$pid" ] && { stop_pid "$pid"; any=1; }
  if [ "${CLEARRIG_SLURM_WATCHDOG:-0}" != 1 ]; then
    stop_pid "$(pidfile "$D/run/watchdog.sleep")" KILL
    stop_pid "$(pidfile "$D/run/watchdog.pid")" KILL
  fi
  rm -f "$D"/run/*.pid "$D"/run/*.spawn "$D/run/watchdog.sleep" "$D/run/netns" "$D/munge.sock" "$D/munge.sock.lock"
  [ "$any" = 1 ] && echo "slurm_cluster: '$NAME' ($D) down" || echo "slurm_cluster: '$NAME' ($D) was not up"
}

status() {
  local n pid
  for f in munged slurmctld slurmd-node1 slurmd-node2; do
    pid="$(pidfile "$D/run/$f.pid")"
    if alive "$pid"; then echo "$f: pid $pid"; else echo "$f: not running"; fi
  done
  for h in "${HOSTS[@]}"; do
    n="$(ns "$h")"
    if exists "$n"; then echo "$h: namespace $n, $(addr "$h"), processes: $(ip netns pids "$n" | wc -l)"; else echo "$h: not up"; fi
  done
  exists "$(ns ctl)" && in_ns ctl timeout 10 sinfo -N -o '%N %P %t %C' || true
}

cmd="${1:-}"
shift || true
case "$cmd" in
  up|down|status|exec|addr|env) ;;
  *) die "usage: slurm_cluster.sh up DIR | down DIR | status DIR | exec DIR HOST CMD... | addr DIR HOST | env DIR" ;;
esac
[ $# -ge 1 ] || die "$cmd: missing DIR"
if [ "$cmd" = up ]; then
  [ "$(id -u)" -eq 0 ] || skip "needs root (network namespaces, slurmd as root)"
  D="$(absdir "$1")"
else D="$(cd "$1" 2>/dev/null && pwd)" || die "no directory '$1'"; fi
shift
# The other commands use the prefix and subnet DIR was brought up with.
if [ "$cmd" != up ] && [ -f "$D/cluster.env" ]; then
  NAME="$(sed -n 's/^NAME=//p' "$D/cluster.env")"; SUBNET="$(sed -n 's/^SUBNET=//p' "$D/cluster.env")"
  BR="${NAME}-br"
fi
case "$cmd" in
  up) up ;;
  down) down_all ;;
  status) status ;;
  env) client_env ;;
  addr) [ $# -eq 1 ] || die "usage: addr DIR HOST"; addr "$1" ;;
  exec)
    [ $# -ge 2 ] || die "usage: exec DIR HOST CMD..."
    h="$1"; shift
    index "$h" >/dev/null
    exists "$(ns "$h")" || { echo "slurm_cluster: '$NAME' is not up" >&2; exit 1; }
    exec nsenter --net="/run/netns/$(ns "$h")" env "$(client_env)" "$@" ;;
esac
