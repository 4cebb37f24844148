#!/usr/bin/env bash
# Runs every ClearRig test: installs what is missing, builds (warnings are errors), runs CTest.
#   deploy/run-tests.sh [extra ctest args, e.g. -L unit]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/deploy/setup.sh"
cd "$here/build"
ctest --output-on-failure --no-tests=error -j "$(nproc)" --timeout 600 "$@"
