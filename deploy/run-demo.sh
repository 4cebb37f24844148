#!/usr/bin/env bash
# The main job: installs what is missing, builds, runs the demo campaign (every method and the
# HIL rig) into out/demo.db and serves the results on http://127.0.0.1:8080 until Ctrl-C.
#   deploy/run-demo.sh [--listen HOST:PORT] [--no-serve]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/deploy/setup.sh"
mkdir -p "$here/out"
exec "$here/build/clearance/cli/clearance" demo --db "$here/out/demo.db" "$@"
