#!/usr/bin/env bash
# The three-host ClearRig lab inside network namespaces on one machine (docs/lab.md):
#   plant  (real-time PC: rig-plant)        SUBNET.1
#   fc     (flight computer: rig-scas)      SUBNET.2
#   ws     (workstation: clearance run, the discovery server, clearance serve)  SUBNET.3
#   rogue  (only with CLEARRIG_LAB_ROGUE=1: a stranger's laptop on the lab network) SUBNET.4
# joined by a bridge that lives in a namespace of its own, so nothing is added to this machine's
# own network. The subnet exists only inside these namespaces; links have MTU 1500 and multicast off.
#
#   deploy/lab/netns-lab.sh up | down | status
#   deploy/lab/netns-lab.sh exec HOST CMD...   run CMD on HOST with its lab environment
#   deploy/lab/netns-lab.sh link HOST down|up  cut or restore HOST's link (a lab link fault)
#   deploy/lab/netns-lab.sh addr HOST          print HOST's address
#
# Environment: CLEARRIG_LAB_NAME (namespace prefix, default "crlab"), CLEARRIG_LAB_SUBNET (first
# three octets, default 10.77.77), CLEARRIG_LAB_DISCOVERY (server (default) | peers),
# CLEARRIG_LAB_ROGUE (1: a fourth host, rogue, that is no peer of the rig's hosts). `exec`
# sets CLEARRIG_LAB_INTERFACE to HOST's address and, for the discovery mode, either
# CLEARRIG_DISCOVERY_SERVER=<ws>:11811 or CLEARRIG_LAB_PEERS=<the other hosts>. Needs root
# (CAP_NET_ADMIN); exit 77 when it cannot create namespaces.
set -euo pipefail

NAME="${CLEARRIG_LAB_NAME:-crlab}"
SUBNET="${CLEARRIG_LAB_SUBNET:-10.77.77}"
DISCOVERY="${CLEARRIG_LAB_DISCOVERY:-server}"
DS_PORT="${CLEARRIG_LAB_DS_PORT:-11811}"
HOSTS=(plant fc ws)
RIG_HOSTS=(plant fc ws)  # each other's static peers; rogue is not one of them
[ "${CLEARRIG_LAB_ROGUE:-0}" = 1 ] && HOSTS+=(rogue)
BR="${NAME}-br"

die() { echo "netns-lab: $*" >&2; exit 2; }
ns() { echo "${NAME}-$1"; }
index() {
  case "$1" in plant) echo 1 ;; fc) echo 2 ;; ws) echo 3 ;; rogue) echo 4 ;; *) die "unknown host '$1' (plant, fc, ws, rogue)" ;; esac
}
addr() { echo "${SUBNET}.$(index "$1")"; }
exists() { ip netns list 2>/dev/null | awk '{print $1}' | grep -qx "$1"; }

up() {
  if ! ip netns add "$BR" 2>/dev/null; then
    if exists "$BR"; then die "lab '$NAME' is already up (netns-lab.sh down first)"; fi
    echo "netns-lab: cannot create network namespaces (needs root / CAP_NET_ADMIN)" >&2
    exit 77
  fi
  ip -n "$BR" link set lo up
  ip -n "$BR" link add br0 type bridge
  ip -n "$BR" link set br0 mtu 1500 multicast off up
  for h in "${HOSTS[@]}"; do
    local n; n="$(ns "$h")"
    ip netns add "$n"
    ip -n "$n" link set lo up
    # The pair is made inside the bridge's namespace; one end moves to the host as lab0.
    ip -n "$BR" link add "to-$h" type veth peer name lab0 netns "$n"
    ip -n "$BR" link set "to-$h" master br0 mtu 1500 multicast off up
    ip -n "$n" link set lab0 mtu 1500 multicast off up
    ip -n "$n" addr add "$(addr "$h")/24" dev lab0
  done
  echo "netns-lab: '$NAME' up: plant $(addr plant), fc $(addr fc), ws $(addr ws)$( [ "${#HOSTS[@]}" -gt 3 ] && echo ", rogue $(addr rogue)") (discovery $DISCOVERY)"
}

down() {
  local any=0
  for n in "$BR" "$(ns plant)" "$(ns fc)" "$(ns ws)" "$(ns rogue)"; do
    if exists "$n"; then
      # Processes left in a namespace keep it alive: end them first.
      for pid in $(ip netns pids "$n" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
      ip netns del "$n" 2>/dev/null || true
      any=1
    fi
  done
  [ "$any" = 1 ] && echo "netns-lab: '$NAME' down" || echo "netns-lab: '$NAME' was not up"
}

status() {
  for h in "${HOSTS[@]}"; do
    local n; n="$(ns "$h")"
    if exists "$n"; then
      local state; state="$(ip -n "$BR" -br link show "to-$h" 2>/dev/null | awk '{print $2}')"
      echo "$h: namespace $n, lab0 $(ip -n "$n" -br -4 addr show lab0 | awk '{print $3}'), link ${state:-?}, processes: $(ip netns pids "$n" | wc -l)"
    else
      echo "$h: not up"
    fi
  done
}

lab_env() {
  local h="$1" others=()
  # The rig's hosts are each other's peers; the rogue knows them (it has read the lab's wiki).
  for o in "${RIG_HOSTS[@]}"; do [ "$o" = "$h" ] || others+=("$(addr "$o")"); done
  echo "CLEARRIG_LAB_INTERFACE=$(addr "$h")"
  if [ "$DISCOVERY" = peers ]; then
    (IFS=,; echo "CLEARRIG_LAB_PEERS=${others[*]}")
  else
    echo "CLEARRIG_DISCOVERY_SERVER=$(addr ws):$DS_PORT"
  fi
}

cmd="${1:-}"
shift || true
case "$cmd" in
  up) up ;;
  down) down ;;
  status) status ;;
  addr) [ $# -eq 1 ] || die "usage: addr HOST"; addr "$1" ;;
  env) [ $# -eq 1 ] || die "usage: env HOST"; index "$1" >/dev/null; lab_env "$1" ;;
  link)
    [ $# -eq 2 ] || die "usage: link HOST down|up"
    index "$1" >/dev/null
    case "$2" in down|up) ip -n "$BR" link set "to-$1" "$2" ;; *) die "link: expected down or up" ;; esac ;;
  exec)
    [ $# -ge 2 ] || die "usage: exec HOST CMD..."
    h="$1"; shift
    index "$h" >/dev/null
    exists "$(ns "$h")" || die "lab '$NAME' is not up"
    mapfile -t envs < <(lab_env "$h")
    exec ip netns exec "$(ns "$h")" env "${envs[@]}" "$@" ;;
  *) die "usage: netns-lab.sh up|down|status|addr HOST|env HOST|link HOST down|up|exec HOST CMD..." ;;
esac
