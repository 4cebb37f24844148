#!/usr/bin/env bash
# ClearRig's own clearance regression gate (docs/ci.md): runs the regression campaigns fresh,
# compares each against its committed baseline with --fail-on-regression, and checks that the
# gate can fail (the detuned candidate must exit 3). Usage: check.sh CLEARANCE_EXE WORK_DIR
set -euo pipefail
exe=${1:?usage: check.sh CLEARANCE_EXE WORK_DIR}
work=${2:?usage: check.sh CLEARANCE_EXE WORK_DIR}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
campaigns=$root/deploy/campaigns
rm -rf "$work"
mkdir -p "$work"

junit_flag() {  # --junit when this build of `clearance run` has it
  if "$exe" run --help 2>/dev/null | grep -q -- '--junit'; then echo "--junit $1"; fi
}

status=0
for name in qtw mh1000; do
  echo "== regression-$name: fresh run"
  # shellcheck disable=SC2046
  "$exe" --log-level warn run "$campaigns/regression-$name.yaml" --db "$work/$name.db" --quiet \
    $(junit_flag "$work/$name.junit.xml")
  echo "== regression-$name: compare against tests/regression/$name.sqlite"
  set +e
  "$exe" compare "$here/$name.sqlite" "$work/$name.db" --fail-on-regression | tee "$work/$name.compare.txt"
  rc=${PIPESTATUS[0]}
  set -e
  if [ "$rc" -ne 0 ]; then
    echo "FAIL: regression-$name: compare exited $rc (3 = clearance regressed, 2 = not comparable)"
    status=1
  fi
done

# The gate must be able to fail: the detuned gain schedule loses cleared nodes and boxes.
echo "== regression-qtw-detuned: must be caught"
"$exe" --log-level warn run "$campaigns/regression-qtw-detuned.yaml" --db "$work/qtw-detuned.db" --quiet
set +e
"$exe" compare "$here/qtw.sqlite" "$work/qtw-detuned.db" --fail-on-regression > "$work/qtw-detuned.compare.txt"
rc=$?
set -e
if [ "$rc" -ne 3 ]; then
  cat "$work/qtw-detuned.compare.txt"
  echo "FAIL: the detuned candidate exited $rc, expected 3"
  status=1
else
  grep -A3 '^result:' "$work/qtw-detuned.compare.txt" | cut -c1-200
  echo "ok: the detuned candidate fails the gate (exit 3)"
fi
exit $status
