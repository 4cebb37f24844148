#!/usr/bin/env bash
# Re-creates the committed baselines tests/regression/{qtw,mh1000}.sqlite from the regression
# campaigns. Run it only when a clearance change is intended, and commit the result with a
# message that says why the cleared region changed. Usage: update-baselines.sh CLEARANCE_EXE
set -euo pipefail
exe=${1:?usage: update-baselines.sh CLEARANCE_EXE}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
for name in qtw mh1000; do
  out=$here/$name.sqlite
  rm -f "$out" "$out-wal" "$out-shm"
  "$exe" --log-level warn run "$root/deploy/campaigns/regression-$name.yaml" --db "$out" --quiet --jobs 1
  # One self-contained file in rollback-journal mode: readers never create -wal/-shm beside it.
  sqlite3 "$out" "PRAGMA journal_mode=DELETE; VACUUM;" >/dev/null
  echo "$out: $(du -k "$out" | cut -f1) KiB"
done
