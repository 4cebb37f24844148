#!/usr/bin/env bash
# Installs the ClearRig lab units of one host (docs/lab.md, "Lab deployment with systemd"):
#   plant -> clearrig-rig-plant   fc -> clearrig-rig-scas   ws -> clearrig-discovery, clearrig-serve
# copies them from deploy/lab/systemd/ to /etc/systemd/system/, the host's env file
# deploy/lab/hosts/HOST.env to /etc/clearrig/clearrig.env (the one it replaces is kept as
# clearrig.env.bak), creates the system user `clearrig` the units run as, and reloads systemd.
# It never enables or starts a unit: that is `systemctl enable --now UNIT`, printed at the end.
#   deploy/lab/install-units.sh HOST [--prefix DIR] [--dry-run] [--root DIR]
#     --prefix DIR  where ClearRig is checked out and built on HOST (CLEARRIG_PREFIX of the
#                   installed env file; default: the host file's, /opt/clearrig)
#     --dry-run     print what it would do, change nothing (needs no root)
#     --root DIR    install below DIR instead of / (an image; skips the user and the reload)
# Exit 2: unknown host or option.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
usage() { sed -n '8,12p' "$0" | sed 's/^# \{0,1\}//' >&2; }
die() { echo "install-units: $*" >&2; exit 2; }

host="" prefix="" dry=0 root=""
while [ $# -gt 0 ]; do
  case "$1" in
    --prefix) [ $# -ge 2 ] || die "--prefix needs a directory"; prefix="$2"; shift 2 ;;
    --prefix=*) prefix="${1#--prefix=}"; shift ;;
    --root) [ $# -ge 2 ] || die "--root needs a directory"; root="$2"; shift 2 ;;
    --dry-run|-n) dry=1; shift ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *) [ -z "$host" ] || die "one HOST only (got '$host' and '$1')"; host="$1"; shift ;;
  esac
done
[ -n "$host" ] || { usage; die "no HOST given (plant, fc, ws)"; }
case "$host" in
  plant) units=(clearrig-rig-plant.service) ;;
  fc) units=(clearrig-rig-scas.service) ;;
  ws) units=(clearrig-discovery.service clearrig-serve.service) ;;
  *) die "unknown host '$host' (plant, fc, ws: the hosts of deploy/lab/hosts/)" ;;
esac
env_src="$here/hosts/$host.env"
[ -f "$env_src" ] || die "no env file $env_src"
if [ -n "$prefix" ]; then
  [[ "$prefix" = /* ]] || die "--prefix '$prefix' is not an absolute path"
  [[ "$prefix" != *[[:space:]\"\'\$\;]* ]] || die "--prefix '$prefix': no spaces, quotes, \$ or ; please"
fi
[ "$dry" = 1 ] || [ -n "$root" ] || [ "$(id -u)" = 0 ] || die "needs root (or --dry-run)"

run() {  # CMD...: print it; run it unless --dry-run
  echo "+ $*"
  [ "$dry" = 1 ] || "$@"
}
unit_dir="$root/etc/systemd/system"
env_dir="$root/etc/clearrig"
env_dst="$env_dir/clearrig.env"

# The host's env file, with the prefix of --prefix.
tmp="$(mktemp)"; trap 'rm -f "$tmp"' EXIT
if [ -n "$prefix" ]; then
  sed "s|^CLEARRIG_PREFIX=.*|CLEARRIG_PREFIX=$prefix|" "$env_src" > "$tmp"
else
  cp "$env_src" "$tmp"
fi
installed_prefix="$(sed -n 's/^CLEARRIG_PREFIX=//p' "$tmp")"

if [ -z "$root" ]; then
  if id -u clearrig >/dev/null 2>&1; then
    echo "# user clearrig exists"
  else
    run useradd --system --user-group --no-create-home --home-dir /nonexistent --shell /usr/sbin/nologin clearrig
  fi
fi
run install -d -m 0755 "$env_dir" "$unit_dir"
if [ -f "$env_dst" ] && ! cmp -s "$tmp" "$env_dst"; then
  run cp -p "$env_dst" "$env_dst.bak"
fi
echo "# $env_dst <- $env_src (CLEARRIG_PREFIX=$installed_prefix)"
run install -m 0644 "$tmp" "$env_dst"
for u in "${units[@]}"; do
  run install -m 0644 "$here/systemd/$u" "$unit_dir/$u"
done
if [ -z "$root" ] && [ -d /run/systemd/system ]; then
  run systemctl daemon-reload
fi
[ -x "$installed_prefix/build/rig/rig-plant" ] || [ -x "$installed_prefix/build/clearance/cli/clearance" ] ||
  echo "install-units: warning: no ClearRig build below $installed_prefix (deploy/setup.sh there, or --prefix)" >&2
echo "# installed, nothing started. Next: systemctl enable --now ${units[*]%.service}"
