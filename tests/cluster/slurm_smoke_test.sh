#!/usr/bin/env bash
# Smoke test of tests/cluster/slurm_cluster.sh: a real Slurm cluster runs job arrays, and an
# array task whose work is killed is requeued and rerun to completion.
#
#   tests/cluster/slurm_smoke_test.sh [DIR]   (DIR: a fresh temp dir by default, removed on PASS
#                                              unless CLEARRIG_SLURM_KEEP=1)
# Exit: 0 all PASS, 1 a FAIL, 77 skipped (not root / no namespaces / slurm-wlm missing).
# Bounded: every wait has a timeout and the whole test is stopped (FAIL) after
# CLEARRIG_SLURM_SMOKE_TIMEOUT s (default 170); it takes ~60 s idle, ~75 s with the machine's
# load at 8 on 2 cores; a trap always runs `slurm_cluster.sh down`.
#
# What it checks
#   1. sbatch --parsable --array=0-3 --requeue: the four tasks write DIR/out-<task> with
#      SLURM_ARRAY_TASK_ID/COUNT/MIN/MAX, SLURM_RESTART_COUNT and SLURMD_NODENAME and finish; the
#      nodes used are reported (they spread: 2 on node1, 2 on node2). Licenses=rig:1 exists.
#   2. Requeue of a killed array task. The batch script runs the work as a CHILD (`cmd & wait $!`,
#      not exec) so it survives the child's death and sees its status (137 for SIGKILL). Each
#      case submits, before any kill, one job --dependency=afterok:<arrayjob> (whole array) and
#      one --dependency=afterok:<J>_0:<J>_1:... (every task), then checks that every task
#      COMPLETED, the killed one with SLURM_RESTART_COUNT=1 (Restarts=1) on its rerun, and that
#      the dependents ran after the last rerun ended. Measured (22.05.8): a requeued task is held
#      Reason=BeginTime for ~cred_expire (5 s here) and done 8-11 s after the kill.
#      requeue-exit     the child is SIGKILLed (`kill -KILL <pid>`, a crashed worker), or the work
#                       is an srun step killed with `scancel --signal=KILL J_T.0` (the batch script
#                       survives, srun returns 137); the script exits 137 and slurm.conf
#                       RequeueExit=137 requeues it. Per-task afterok: runs. Whole-array afterok:
#                       DependencyNeverSatisfied for good (the array remembers the 137).
#      self-requeue     the child is SIGKILLed; the script runs
#                       `scontrol requeue ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}` itself
#                       (then waits to be killed). Both afterok forms run. <- the recipe
#      scontrol-requeue `scontrol requeue J_T` from outside while the task runs. Both forms run.
#      scancel-kill     `scancel --signal=KILL J_T` is a CANCEL: without a step id a SIGKILL goes
#                       through slurmctld as a job kill (state CANCELLED, ExitCode 0:15, no
#                       requeue, RequeueExit does not apply; the same with --full; with --batch the
#                       task ends FAILED 0:9, also not requeued). `scontrol requeue J_T` brings the
#                       CANCELLED task back (restart 1, completes), but both afterok forms are
#                       DependencyNeverSatisfied; `scontrol update JobId=<dep>
#                       Dependency=afterok:<J>_0:<J>_1` re-arms the per-task form (the
#                       whole-array form cannot be re-armed).
set -uo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
CL="$here/slurm_cluster.sh"
T_START="$(date +%s.%N)"
own=0
if [ $# -ge 1 ]; then D="$1"; mkdir -p "$D"; D="$(cd "$D" && pwd)"; else D="$(mktemp -d /tmp/crslurm-smoke.XXXXXX)"; own=1; fi
fails=0
now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN{printf "%.1f", b-a}'; }
pass() { echo "PASS: [+$(since "$T_START")s] $*"; }
fail() { echo "FAIL: [+$(since "$T_START")s] $*"; fails=$((fails + 1)); }
sl() { "$CL" exec "$D" ctl timeout 20 "$@"; }

cleanup() {
  [ -n "${wd_pid:-}" ] && kill "$wd_pid" 2>/dev/null
  "$CL" down "$D" >/dev/null 2>&1 || true
  if [ "$fails" -eq 0 ] && [ "${CLEARRIG_SLURM_KEEP:-0}" != 1 ] && [ "$own" = 1 ]; then rm -rf "$D"; fi
}
trap cleanup EXIT
trap 'fail "interrupted or over the time limit (DIR $D kept, logs in $D/log)"; exit 1' INT TERM
# The whole test is bounded: TERM to this shell after CLEARRIG_SLURM_SMOKE_TIMEOUT seconds.
sleep "${CLEARRIG_SLURM_SMOKE_TIMEOUT:-170}" </dev/null >/dev/null 2>&1 && kill -TERM $$ 2>/dev/null &
wd_pid=$!

# Wait (bounded) until "$@" succeeds; $1 = seconds.
wait_for() {
  local t="$1"; shift
  local end=$(( $(date +%s) + t ))
  until "$@" >/dev/null 2>&1; do [ "$(date +%s)" -lt "$end" ] || return 1; sleep 0.5; done
}
gone() { [ -z "$(sl squeue -h -j "$1" 2>/dev/null)" ]; }
field() { sed -n "s/.*\b$2=\([^ ]*\).*/\1/p" "$1" 2>/dev/null | tail -n 1; }
jobstate() { sl scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -n 1; }
jobexit() { sl scontrol show job "$1" 2>/dev/null | sed -n 's/.* ExitCode=\([0-9:]*\).*/\1/p' | head -n 1; }

t0="$(now)"
"$CL" up "$D"
rc=$?
[ "$rc" -eq 77 ] && { echo "SKIP: slurm cluster unavailable"; exit 77; }
[ "$rc" -eq 0 ] || { fail "slurm_cluster.sh up (exit $rc)"; exit 1; }
pass "cluster up in $(since "$t0")s"
lic="$(sl scontrol show license rig 2>/dev/null | grep -o 'Total=[0-9]*' | head -n 1)"
[ "$lic" = Total=1 ] && pass "license rig: $lic" || fail "license rig: '$lic'"

# --- 1. a plain array --------------------------------------------------------------------------
cat >"$D/array.sh" <<'EOF'
#!/bin/bash
echo "task=$SLURM_ARRAY_TASK_ID count=$SLURM_ARRAY_TASK_COUNT min=$SLURM_ARRAY_TASK_MIN max=$SLURM_ARRAY_TASK_MAX restart=${SLURM_RESTART_COUNT:-0} node=$SLURMD_NODENAME host=$(hostname) job=$SLURM_JOB_ID arrayjob=$SLURM_ARRAY_JOB_ID" >"out-$SLURM_ARRAY_TASK_ID"
sleep 2
EOF
chmod +x "$D/array.sh"
t0="$(now)"
J="$(sl sbatch --parsable --array=0-3 --requeue --chdir="$D" -o "$D/array-%A_%a.log" "$D/array.sh")"
if [[ "$J" =~ ^[0-9]+$ ]]; then pass "sbatch --array=0-3 -> job $J"; else fail "sbatch: '$J'"; exit 1; fi
if wait_for 60 gone "$J"; then pass "array $J finished in $(since "$t0")s"; else fail "array $J not finished after 60 s"; sl squeue; fi
nodes=()
for t in 0 1 2 3; do
  f="$D/out-$t"
  if [ "$(field "$f" task)" = "$t" ] && [ "$(field "$f" count)" = 4 ] && [ "$(field "$f" min)" = 0 ] \
     && [ "$(field "$f" max)" = 3 ] && [ "$(field "$f" restart)" = 0 ] && [ "$(field "$f" arrayjob)" = "$J" ] \
     && [ "$(jobstate "${J}_$t")" = COMPLETED ]; then
    pass "task $t: $(cat "$f")"
  else
    fail "task $t: '$(cat "$f" 2>/dev/null)' state $(jobstate "${J}_$t")"
  fi
  nodes+=("$(field "$f" node)")
done
used="$(printf '%s\n' "${nodes[@]}" | sort -u | tr '\n' ' ')"
if [ "$(printf '%s\n' "${nodes[@]}" | sort -u | grep -c .)" -ge 2 ]; then pass "tasks spread over nodes: $used"
else echo "NOTE: all tasks ran on: $used (the scheduler packed them)"; fi

# --- 2.. requeue of killed array tasks ---------------------------------------------------------
cat >"$D/work.sh" <<'EOF'
#!/bin/bash
# Array task: on its first attempt the tasks in $LONG_TASKS run a long child (as an srun step for
# those in $SRUN_TASKS); files are keyed <arrayjob>-<task>.
t=$SLURM_ARRAY_TASK_ID r=${SLURM_RESTART_COUNT:-0} k="$SLURM_ARRAY_JOB_ID-$SLURM_ARRAY_TASK_ID"
echo "$(date +%s.%N) start task=$t restart=$r node=$SLURMD_NODENAME" >>"attempts-$k"
if [ "$r" = 0 ] && [[ " $LONG_TASKS " == *" $t "* ]]; then
  if [[ " ${SRUN_TASKS:-} " == *" $t "* ]]; then srun --ntasks=1 sleep 300 & else sleep 300 & fi
  echo $! >"child-$k"
  wait $!
  rc=$?
  if [ "$rc" = 137 ] && [ "${SELF_REQUEUE:-0}" = 1 ]; then
    # The script requeues its own task (and is then killed by Slurm); bounded wait for that.
    echo "$(date +%s.%N) end task=$t restart=$r rc=$rc self-requeue" >>"attempts-$k"
    scontrol requeue "${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}"
    sleep 60
    exit 1
  fi
else
  sleep 1
  rc=0
fi
echo "$(date +%s.%N) end task=$t restart=$r rc=$rc" >>"attempts-$k"
[ "$rc" = 0 ] && echo "task=$t restart=$r count=$SLURM_ARRAY_TASK_COUNT node=$SLURMD_NODENAME" >"final-$k"
exit $rc
EOF
cat >"$D/after.sh" <<'EOF'
#!/bin/bash
echo "$(date +%s.%N) dependent ran node=$SLURMD_NODENAME" >"after-$SLURM_JOB_ID"
EOF
chmod +x "$D/work.sh" "$D/after.sh"

# kill_auto R: task 1's child is SIGKILLed (a crashed worker), task 3's srun step gets
# `scancel --signal=KILL R_3.0`; both scripts exit 137 and RequeueExit=137 requeues them.
kill_auto() {
  local R="$1" t
  kill -KILL "$(cat "$D/child-$R-1")"
  sl scancel --signal=KILL "${R}_3.0" || fail "scancel --signal=KILL ${R}_3.0"
  for t in 1 3; do
    wait_for 15 grep -q "restart=0 rc=" "$D/attempts-$R-$t"
    if grep -q "restart=0 rc=137" "$D/attempts-$R-$t"; then pass "task ${R}_$t first attempt ended rc=137 (requeued by RequeueExit=137)"
    else fail "task ${R}_$t first attempt: $(tr '\n' ';' <"$D/attempts-$R-$t")"; fi
  done
}
# kill_self R: task 1's child is SIGKILLed; the script (SELF_REQUEUE=1) runs
# `scontrol requeue ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}` itself.
kill_self() {
  local R="$1"
  kill -KILL "$(cat "$D/child-$R-1")"
  wait_for 15 grep -q "restart=0 rc=" "$D/attempts-$R-1"
  if grep -q "restart=0 rc=137 self-requeue" "$D/attempts-$R-1"; then pass "task ${R}_1 first attempt: child rc=137, the script requeued itself"
  else fail "task ${R}_1 first attempt: $(tr '\n' ';' <"$D/attempts-$R-1")"; fi
}
# kill_requeue R: `scontrol requeue R_1` while it runs.
kill_requeue() {
  sl scontrol requeue "${1}_1" && pass "scontrol requeue ${1}_1 (running) accepted" || fail "scontrol requeue ${1}_1"
}
# kill_scancel R: `scancel --signal=KILL R_1` (the task is CANCELLED, not requeued), then
# `scontrol requeue R_1`.
kill_scancel() {
  local R="$1"
  sl scancel --signal=KILL "${R}_1" || fail "scancel --signal=KILL ${R}_1"
  if wait_for 15 eval '[ "$(jobstate "${R}_1")" = CANCELLED ]'; then
    sleep 2
    local st; st="$(jobstate "${R}_1")"
    [ "$st" = CANCELLED ] && pass "task ${R}_1 after 'scancel --signal=KILL ${R}_1': CANCELLED, ExitCode $(jobexit "${R}_1"), not requeued by itself" \
      || fail "task ${R}_1 left CANCELLED by itself: $st"
  else
    fail "task ${R}_1 after scancel: $(jobstate "${R}_1")"
  fi
  sl scontrol requeue "${R}_1" && pass "scontrol requeue ${R}_1 (CANCELLED) accepted" || fail "scontrol requeue ${R}_1"
}

# run_case NAME MAXTASK "LONG TASKS" "SRUN TASKS" KILLFN [SELF_REQUEUE]
run_case() {
  local name="$1" max="$2" long="$3" srun="$4" killfn="$5" self="${6:-0}" t R AW AT deps="" t0
  echo "--- case $name: array 0-$max, long first attempt: $long${srun:+ (srun: $srun)}, kill: $killfn"
  t0="$(now)"
  R="$(sl env LONG_TASKS="$long" SRUN_TASKS="$srun" SELF_REQUEUE="$self" sbatch --parsable --array=0-"$max" --requeue --chdir="$D" -o "$D/work-%A_%a.log" "$D/work.sh")"
  for t in $(seq 0 "$max"); do deps="$deps:${R}_$t"; done
  AW="$(sl sbatch --parsable --dependency=afterok:"$R" --chdir="$D" -o "$D/after-%j.log" "$D/after.sh")"
  AT="$(sl sbatch --parsable --dependency=afterok"$deps" --chdir="$D" -o "$D/after-%j.log" "$D/after.sh")"
  if [[ "$R" =~ ^[0-9]+$ && "$AW" =~ ^[0-9]+$ && "$AT" =~ ^[0-9]+$ ]]; then
    pass "$name: array $R; dependents $AW (afterok:$R) and $AT (afterok$deps)"
  else fail "$name: sbatch: '$R' '$AW' '$AT'"; return; fi
  running() { local t; for t in $long; do [ -s "$D/child-$R-$t" ] || return 1; done
    for t in $srun; do sl squeue -h -s -j "${R}_$t" | grep -q "${R}_$t\.0" || return 1; done; }
  wait_for 30 running && pass "$name: tasks $long running their long child" || { fail "$name: tasks $long not all running"; sl squeue; }
  [ "$(jobstate "$AT")" = PENDING ] && pass "$name: dependent $AT pending while the array runs" || fail "$name: dependent $AT is $(jobstate "$AT")"
  local tk; tk="$(now)"
  "$killfn" "$R"
  if wait_for 60 gone "$R"; then pass "$name: array $R done $(since "$tk")s after the kill"; else fail "$name: array $R not done 60 s after the kill: $(sl squeue -h -j "$R" -o '%i %T %r' | tr '\n' ' ')"; fi
  local last_end=0 want e
  for t in $(seq 0 "$max"); do
    if [[ " $long " == *" $t "* ]]; then want=1; else want=0; fi
    if [ "$(jobstate "${R}_$t")" = COMPLETED ] && [ "$(field "$D/final-$R-$t" restart)" = "$want" ] && [ "$(field "$D/final-$R-$t" count)" = $((max + 1)) ]; then
      pass "$name: task ${R}_$t COMPLETED, SLURM_RESTART_COUNT=$want on its final run ($(field "$D/final-$R-$t" node)), Restarts=$(sl scontrol show job "${R}_$t" | sed -n 's/.*Restarts=\([0-9]*\).*/\1/p')"
    else
      fail "$name: task ${R}_$t: $(jobstate "${R}_$t"), final '$(cat "$D/final-$R-$t" 2>/dev/null)', attempts: $(tr '\n' ';' <"$D/attempts-$R-$t" 2>/dev/null)"
    fi
    e="$(awk '/ end .* rc=0/{print $1}' "$D/attempts-$R-$t" 2>/dev/null | tail -n 1)"
    [ -n "$e" ] && last_end="$(awk -v a="$last_end" -v b="$e" 'BEGIN{print (b>a)?b:a}')"
  done
  # The per-task afterok job must run, after the last rerun ended.
  settled() { [ "$(jobstate "$1")" = COMPLETED ] || sl scontrol show job "$1" | grep -q 'Reason=DependencyNeverSatisfied'; }
  wait_for 20 settled "$AT"
  if [ "$(jobstate "$AT")" != COMPLETED ]; then
    echo "NOTE: [+$(since "$T_START")s] $name: dependent $AT is $(jobstate "$AT") $(sl scontrol show job "$AT" | grep -o 'Reason=[^ ]*'); re-arming: scontrol update JobId=$AT Dependency=afterok$deps"
    sl scontrol update JobId="$AT" Dependency=afterok"$deps"
    wait_for 20 eval '[ "$(jobstate "$AT")" = COMPLETED ]'
  fi
  local dep; dep="$(awk '{print $1}' "$D/after-$AT" 2>/dev/null)"
  if [ "$(jobstate "$AT")" = COMPLETED ] && [ -n "$dep" ] && awk -v a="$last_end" -v b="$dep" 'BEGIN{exit !(b>=a)}'; then
    pass "$name: dependent $AT (afterok per task) ran $(awk -v a="$last_end" -v b="$dep" 'BEGIN{printf "%.1f", b-a}')s after the last rerun ended"
  else
    fail "$name: dependent $AT: $(jobstate "$AT") $(sl scontrol show job "$AT" | grep -o 'Reason=[^ ]*'), ran at '${dep:-never}', last task end $last_end"
  fi
  # The whole-array afterok: reported, not required (see the header).
  wait_for 10 settled "$AW"
  local wdep; wdep="$(awk '{print $1}' "$D/after-$AW" 2>/dev/null)"
  echo "NOTE: [+$(since "$T_START")s] $name: dependent $AW (afterok:$R, the whole array): $(jobstate "$AW") $(sl scontrol show job "$AW" | grep -o 'Reason=[^ ]*')${wdep:+, ran $(awk -v a="$last_end" -v b="$wdep" 'BEGIN{printf "%.1f", b-a}')s after the last rerun ended}"
  if [ -n "$wdep" ] && ! awk -v a="$last_end" -v b="$wdep" 'BEGIN{exit !(b>=a)}'; then fail "$name: dependent $AW ran before the last rerun ended"; fi
  [ "$(jobstate "$AW")" = PENDING ] && sl scancel "$AW"
  echo "--- case $name: $(since "$t0")s"
}

run_case requeue-exit 3 "1 3" "3" kill_auto
run_case self-requeue 1 "1" "" kill_self 1
run_case scontrol-requeue 1 "1" "" kill_requeue
run_case scancel-kill 1 "1" "" kill_scancel

echo "smoke test: $(since "$T_START")s total, $fails failure(s)"
[ "$fails" -eq 0 ] || { echo "smoke test: DIR $D kept; logs in $D/log"; exit 1; }
exit 0
