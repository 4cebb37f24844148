#!/usr/bin/env bash
# A sharded campaign on a real Slurm cluster (issue 18, docs/cluster.md), ctest `cluster_slurm`:
#   tests/cluster/cluster_test.sh CLEARANCE DB_DIGEST SOURCE_DIR WORK_DIR
# stands up Slurm 22.05 in network namespaces (tests/cluster/slurm_cluster.sh: munged with its
# own key and socket, slurmctld -D, slurmd -D on node1 and node2, each its own host), then
#   1. `clearance submit --slurm --shards 3` of a QTW campaign with every kind of stage (grid and
#      RSRA split, polynomial and mu whole, a hil stage on the grid's worst cases after the merge,
#      in-process rig): the array and the afterok merge job run, and the merged database equals a
#      single-process run of the same campaign row by row (db_digest) and for `clearance compare`;
#   2. the same with shard 1 killed mid-run (`scancel --signal=KILL JOB_1.0`, the shard's srun
#      step): the task requeues itself, resumes, and the merged database is still identical;
#   3. bad shard arguments (0/0, 5/4, -1/3) exit 2;
#   4. the rig stations as a licence (Licenses=rig:1, `submit --rig-licence rig`): the merge job,
#      which flies the hil stage, waits (Reason=Licenses) while another job holds the licence.
# Exit 0 pass, 1 fail, 77 skipped (not root, no namespaces, slurm-wlm/munge not installed).
# Every wait is bounded; the trap always tears the cluster down.
set -uo pipefail
exe="$1" digest="$2" src="$3" work="$4"
CL="$src/tests/cluster/slurm_cluster.sh"
t_start=$(date +%s)
say() { echo "[cluster $(( $(date +%s) - t_start ))s] $*"; }
fails=0
pass() { say "PASS: $*"; }
fail() { say "FAIL: $*"; fails=$((fails + 1)); }

rm -rf "$work"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
D="$work/slurm"
export CLEARRIG_SLURM_NAME="crclus" CLEARRIG_SLURM_SUBNET="10.78.80" CLEARRIG_SLURM_TTL=900
"$CL" up "$D"
rc=$?
if [ "$rc" -ne 0 ]; then
  [ "$rc" -eq 77 ] && echo "SKIPPED: cannot stand up the test cluster here (see above)"
  exit "$rc"
fi
cleanup() { "$CL" down "$D" >/dev/null 2>&1 || true; }
trap cleanup EXIT
sl() { "$CL" exec "$D" ctl "$@"; }

cat >"$work/campaign.yaml" <<'EOF'
campaign: cluster-qtw
seed: 7
model: {builtin: qtw}
scas: baseline
parameters:
  - {name: tilt_deg, range: [0, 90], nominal: 15}
  - {name: M_w_scale, range: [0.1, 3.0], nominal: 1.0}
criteria:
  - {name: damped, type: d_region, region: [{half_plane: {sigma: 0.02}}, {sector: {zeta_min: 0.2}}]}
  - {name: pitch_step, type: step_response, amplitude_rad: 0.05, duration_s: 30, dt_s: 0.05, overshoot_pct: 60, settling_time_s: 25}
stages:
  - {name: nominal, method: nominal}
  - {name: grid, method: grid, axes: [tilt_deg, M_w_scale], points: 300, batch: 512}
  - {name: map, method: polynomial, axes: [tilt_deg, M_w_scale], criterion: damped}
  - {name: robustness, method: mu, study: qtw_robustness, weights: [WP0], frequencies: 30}
  - {name: random, method: probabilistic, samples: 20000}
  - {name: hil, method: hil, points: worst, from: grid, count: 2}
rig:
  mode: inprocess
  plant_rate_hz: 100
  start_s: 0.5
  noise_seed: 7
EOF

say "single-process reference run"
if ! "$exe" run "$work/campaign.yaml" -q -j 2 --db "$work/single.db" 2>"$work/single.log"; then
  fail "single run"; cat "$work/single.log"; exit 1
fi

# Waits (bounded) until no job of the cluster is left; returns 1 on timeout.
wait_idle() {
  local limit=$1 t=0
  while [ -n "$(sl squeue -h -o %i 2>/dev/null)" ]; do
    sleep 2
    t=$((t + 2))
    if [ "$t" -ge "$limit" ]; then sl squeue; return 1; fi
  done
}

# Submits the campaign into $1 (merged database path); prints the array job id.
submit() {
  local out
  out="$(sl "$exe" submit "$work/campaign.yaml" --slurm --shards 3 --partition rig -j 1 --db "$1" 2>"$work/submit.err")" ||
    { cat "$work/submit.err" >&2; return 1; }
  echo "$out" >&2
  sed -n 's/^array job \([0-9]*\) .*/\1/p' <<<"$out"
}

check_merged() {  # $1 merged db, $2 what
  if [ ! -f "$1" ]; then
    fail "$2: no merged database $1"
    tail -20 "$1.shards/merge.log" "$1.shards"/shard-*.log 2>/dev/null
    return
  fi
  if "$digest" "$work/single.db" "$1"; then pass "$2: merged database equals the single run row by row"
  else fail "$2: merged database differs from the single run"; fi
  if "$exe" compare "$work/single.db" "$1" --fail-on-regression --json >"$work/compare.json" 2>/dev/null &&
     grep -q '"regressions": \[\]' "$work/compare.json" && grep -q '"improvements": \[\]' "$work/compare.json"; then
    pass "$2: clearance compare finds no difference"
  else
    fail "$2: clearance compare"; head -40 "$work/compare.json"
  fi
}

# --- 1. submit, array + merge --------------------------------------------------------------------
say "case 1: submit 3 shards"
J="$(submit "$work/m1.db")" || { fail "submit"; exit 1; }
[[ "$J" =~ ^[0-9]+$ ]] && pass "array job $J submitted with its merge job" || fail "no array job id: '$J'"
if wait_idle 300; then pass "array and merge finished"; else fail "jobs not finished after 300 s"; fi
check_merged "$work/m1.db" "case 1"

# --- 2. a shard killed mid-run is requeued ---------------------------------------------------------
say "case 2: shard 1 killed mid-run"
J="$(submit "$work/m2.db")" || { fail "submit"; exit 1; }
killed=0
for _ in $(seq 1 150); do  # until shard 1's step runs and has stored a batch (bounded, 60 s)
  if sl squeue -h -s -o %i 2>/dev/null | grep -qx "${J}_1\.0" && [ -s "$work/m2.db.shards/shard-1.db" ]; then
    sleep 1
    sl scancel --signal=KILL "${J}_1.0" && killed=1
    break
  fi
  sleep 0.4
done
[ "$killed" = 1 ] && pass "scancel --signal=KILL ${J}_1.0 sent" || fail "shard 1 never ran"
if wait_idle 300; then pass "array (with the requeued task) and merge finished"; else fail "jobs not finished after 300 s"; fi
if grep -q "shard 1 was killed (SIGKILL); requeueing it" "$work/m2.db.shards/shard-1.log"; then
  pass "shard 1 requeued itself after the kill"
else
  fail "no requeue in shard-1.log"; cat "$work/m2.db.shards/shard-1.log"
fi
if grep -q "resuming campaign" "$work/m2.db.shards/shard-1.log"; then
  pass "the rerun of shard 1 resumed its stored batches"
else
  fail "the rerun of shard 1 did not resume"; cat "$work/m2.db.shards/shard-1.log"
fi
restarts="$(sl scontrol show job "${J}_1" 2>/dev/null | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p' | head -1)"
if [ "$restarts" = 1 ]; then pass "scontrol: shard 1 Restarts=1"; else fail "shard 1 Restarts='$restarts'"; fi
check_merged "$work/m2.db" "case 2"

# --- 4. the rig stations as a licence ----------------------------------------------------------------
# The test cluster has Licenses=rig:1. A job holding the licence (as a campaign flying the lab's
# one station would) keeps the merge job, which flies the hil stage, pending with Reason=Licenses
# until the licence is free; then it flies and the result is the single run's.
say "case 4: the rig licence"
B="$(sl sbatch --parsable -L rig:1 -o /dev/null --wrap 'sleep 240')"
out="$(sl "$exe" submit "$work/campaign.yaml" --slurm --shards 1 --partition rig -j 1 --db "$work/m4.db" --rig-licence rig 2>"$work/submit.err")" ||
  { fail "submit with --rig-licence"; cat "$work/submit.err"; }
if grep -qx "#SBATCH --licenses=rig:1" "$work/m4.db.shards/merge.sbatch"; then pass "merge.sbatch asks for rig:1"
else fail "merge.sbatch asks for no licence"; cat "$work/m4.db.shards/merge.sbatch"; fi
M="$(sed -n 's/^merge job \([0-9]*\) .*/\1/p' <<<"$out")"
held=0
for _ in $(seq 1 240); do  # until the array is done and the merge job waits for the licence (bounded, 120 s)
  if [ "$(sl squeue -h -j "$M" -o '%T %r' 2>/dev/null)" = "PENDING Licenses" ]; then held=1; break; fi
  sleep 0.5
done
[ "$held" = 1 ] && pass "merge job $M pending with Reason=Licenses while the licence is held" ||
  { fail "merge job $M never waited for the licence"; sl squeue; }
sl scancel "$B"
if wait_idle 300; then pass "the merge job ran once the licence was free"; else fail "jobs not finished after 300 s"; fi
check_merged "$work/m4.db" "case 4"

# --- 3. bad shard arguments ------------------------------------------------------------------------
for bad in 0/0 5/4 -1/3; do
  "$exe" run "$work/campaign.yaml" -q "--shard=$bad" --db "$work/bad.db" 2>"$work/bad.err"
  rc=$?
  if [ "$rc" -eq 2 ] && grep -q -- "--shard" "$work/bad.err"; then pass "--shard $bad exits 2"
  else fail "--shard $bad: exit $rc: $(cat "$work/bad.err")"; fi
done

say "$fails failure(s)"
[ "$fails" -eq 0 ]
