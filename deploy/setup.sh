#!/usr/bin/env bash
# ClearRig setup: install the Debian packages the build and tests need (only what is missing),
# then configure and build. Idempotent: quiet and fast when everything is present.
#   deploy/setup.sh [--build-dir DIR] [--build-type TYPE] [--sanitize] [--no-build] [--no-werror]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$here/build"
build_type="RelWithDebInfo"
sanitize=OFF
werror=ON
do_build=1
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$2"; shift 2 ;;
    --build-type) build_type="$2"; shift 2 ;;
    --sanitize) sanitize=ON; shift ;;
    --no-werror) werror=OFF; shift ;;
    --no-build) do_build=0; shift ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libyaml-cpp-dev libmuparser-dev libcli11-dev nlohmann-json3-dev
  libsqlite3-dev sqlite3 libssl-dev openssl
  libfastrtps-dev fastddsgen fastdds-tools default-jre-headless
  libcivetweb-dev civetweb
  libgtest-dev libgmock-dev libbenchmark-dev
  chromium wrk curl strace libxml2-utils poppler-utils
  slurm-wlm munge
  cyclonedds-dev cyclonedds-tools
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

[ "$do_build" -eq 1 ] || exit 0
jobs="$(nproc)"
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  launcher=()  # ccache, when the machine has it (not installed by this script)
  if command -v ccache >/dev/null 2>&1; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
    -DCLEARRIG_SANITIZE="$sanitize" -DCLEARRIG_WERROR="$werror" "${launcher[@]}" >/dev/null
else
  cmake "$build_dir" -DCLEARRIG_SANITIZE="$sanitize" -DCLEARRIG_WERROR="$werror" >/dev/null
fi
log="$build_dir/build.log"
if ! cmake --build "$build_dir" -j "$jobs" >"$log" 2>&1; then
  grep -E -B2 -A8 'error|FAILED' "$log" | head -80 >&2
  echo "setup: build failed (full log: $log)" >&2
  exit 1
fi
