#!/usr/bin/env bash
# Checks the settings a ClearRig lab unit needs (deploy/lab/systemd/, docs/lab.md) before it
# starts: every unit runs it as ExecStartPre with the variables of /etc/clearrig/clearrig.env in
# its environment. A missing or malformed setting: one line naming the variable, exit 2 (the
# units' RestartPreventExitStatus), so a bad env file fails the unit at once with the reason in
# `systemctl status` / `journalctl -u`, instead of a taskset or Fast DDS message.
#   deploy/lab/check-env.sh plant|scas|discovery|serve
set -uo pipefail
role="${1:-}"
ENV_FILE=/etc/clearrig/clearrig.env

bad() { echo "check-env ($role): $1" >&2; exit 2; }
need() {  # NAME: set and not empty
  [ -n "${!1:-}" ] || bad "$1: not set (expected in $ENV_FILE)"
}
ipv4() {  # VALUE: a dotted quad, every octet 0-255
  [[ "$1" =~ ^([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})$ ]] || return 1
  local o; for o in "${BASH_REMATCH[@]:1}"; do [ $((10#$o)) -le 255 ] || return 1; done
}
int_in() {  # VALUE LO HI
  [[ "$1" =~ ^[0-9]{1,6}$ ]] && [ $((10#$1)) -ge "$2" ] && [ $((10#$1)) -le "$3" ]
}
check_interface() {
  need CLEARRIG_LAB_INTERFACE
  ipv4 "$CLEARRIG_LAB_INTERFACE" || bad "CLEARRIG_LAB_INTERFACE: '$CLEARRIG_LAB_INTERFACE' is not an IPv4 address"
}
check_port() {  # NAME
  need "$1"
  int_in "${!1}" 1 65535 || bad "$1: '${!1}' is not a UDP/TCP port (1-65535)"
}
check_cpu() {
  need CLEARRIG_CPU
  [[ "$CLEARRIG_CPU" =~ ^[0-9]+(-[0-9]+)?(,[0-9]+(-[0-9]+)?)*$ ]] ||
    bad "CLEARRIG_CPU: '$CLEARRIG_CPU' is not a CPU list (taskset -c, e.g. 1 or 0,2-3)"
  local n; n="$(nproc --all)"
  local c; for c in $(echo "$CLEARRIG_CPU" | tr ',-' '  '); do
    [ "$c" -lt "$n" ] || bad "CLEARRIG_CPU: '$CLEARRIG_CPU' names CPU $c; this host has CPUs 0-$((n - 1))"
  done
}
check_program() {  # PATH below CLEARRIG_PREFIX
  need CLEARRIG_PREFIX
  [[ "$CLEARRIG_PREFIX" = /* ]] || bad "CLEARRIG_PREFIX: '$CLEARRIG_PREFIX' is not an absolute path"
  [ -x "$CLEARRIG_PREFIX/$1" ] || bad "CLEARRIG_PREFIX: no executable $CLEARRIG_PREFIX/$1 (built with deploy/setup.sh?)"
}
check_discovery() {  # the node's discovery: a server list, else static peers
  if [ -n "${CLEARRIG_DISCOVERY_SERVER:-}" ]; then
    local s; IFS=';' read -ra servers <<< "$CLEARRIG_DISCOVERY_SERVER"
    for s in "${servers[@]}"; do
      ipv4 "${s%:*}" && [[ "$s" = *:* ]] && int_in "${s##*:}" 1 65535 ||
        bad "CLEARRIG_DISCOVERY_SERVER: '$s' is not IP:PORT"
    done
  elif [ -n "${CLEARRIG_LAB_PEERS:-}" ]; then
    local p; IFS=',' read -ra peers <<< "$CLEARRIG_LAB_PEERS"
    for p in "${peers[@]}"; do ipv4 "$p" || bad "CLEARRIG_LAB_PEERS: '$p' is not an IPv4 address"; done
  else
    bad "CLEARRIG_DISCOVERY_SERVER (or CLEARRIG_LAB_PEERS): not set (expected in $ENV_FILE); without either the node stays on 127.0.0.1"
  fi
}

case "$role" in
  plant|scas)
    check_program "build/rig/rig-$role"
    need CLEARRIG_DOMAIN
    int_in "$CLEARRIG_DOMAIN" 0 232 || bad "CLEARRIG_DOMAIN: '$CLEARRIG_DOMAIN' is not a DDS domain id (0-232)"
    check_cpu
    check_interface
    check_discovery ;;
  discovery)
    check_interface
    check_port CLEARRIG_DISCOVERY_PORT ;;
  serve)
    check_program build/clearance/cli/clearance
    check_cpu
    need CLEARRIG_DB
    [[ "$CLEARRIG_DB" = /* ]] || bad "CLEARRIG_DB: '$CLEARRIG_DB' is not an absolute path"
    check_port CLEARRIG_HTTP_PORT ;;
  *) echo "usage: check-env.sh plant|scas|discovery|serve" >&2; exit 2 ;;
esac
