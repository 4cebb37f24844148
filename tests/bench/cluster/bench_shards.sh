#!/usr/bin/env bash
# Shard overhead and merge cost of `clearance run --shard I/N` + `clearance merge` (issue 18,
# docs/cluster.md), all in one script so every figure is a ratio against the single run measured
# beside it:
#   - CPU(sum of the N shards) / CPU(single run) for N = 1, 2, 8 (each process -j 1, one after the
#     other, so the CPU time is the work, not the scheduling);
#   - wall(merge of the N shard databases) / wall(single run).
# Campaign: MH1000 with K4, all 16 parameters, criteria stable + s_rgs: a 128 x 128 grid
# (16 384 nodes) and 400 000 RSRA samples = 416 384 evaluations.
#   tests/bench/cluster/bench_shards.sh [CLEARANCE_EXE] [SAMPLES]
set -euo pipefail
exe="${1:-build/clearance/cli/clearance}"
samples="${2:-400000}"
work="$(mktemp -d /tmp/clearrig-bench-shards.XXXXXX)"
trap 'rm -rf "$work"' EXIT
cat >"$work/c.yaml" <<YAML
campaign: bench-shards
seed: 2009
model: {builtin: mh1000}
scas: K4
parameters: all
criteria:
  - {name: stable, type: d_region, region: [{half_plane: {sigma: 0.0}}]}
  - name: s_rgs
    type: modal
    short_period: {wn: [4, 6], zeta: [0.5, 0.9]}
    phugoid: {wn: [1, 1.5], zeta: [0.1, 0.3]}
stages:
  - {name: grid, method: grid, axes: [flight_speed_mps, mass_kg], points: 128}
  - {name: monte-carlo, method: probabilistic, samples: $samples}
YAML
# CPU seconds (user + sys) and wall seconds of one command, appended to $work/t as "cpu wall".
measure() {
  local t0 t1 c0 c1 me=$BASHPID  # this (sub)shell: its cutime/cstime count the waited command
  read -r c0 < <(awk '{print $14+$15+$16+$17}' /proc/$me/stat)
  t0=$(date +%s.%N)
  "$@" >/dev/null 2>"$work/err" || { cat "$work/err" >&2; exit 1; }
  t1=$(date +%s.%N)
  read -r c1 < <(awk '{print $14+$15+$16+$17}' /proc/$me/stat)
  local hz; hz=$(getconf CLK_TCK)
  echo "$(echo "($c1 - $c0) / $hz" | bc -l) $(echo "$t1 - $t0" | bc -l)"
}
read -r cpu1 wall1 < <(measure "$exe" run "$work/c.yaml" -q -j 1 --db "$work/single.db")
printf 'single run: %.2f s CPU, %.2f s wall, %d evaluations\n' "$cpu1" "$wall1" $((16384 + samples))
# The fixed cost of one more process (start, campaign parse, model, a new database): a shard of a
# campaign with only the nominal point.
sed -e '/^stages:/,$d' "$work/c.yaml" >"$work/n.yaml"
printf 'stages:\n  - {name: nominal, method: nominal}\n' >>"$work/n.yaml"
read -r cpu0 _ < <(measure "$exe" run "$work/n.yaml" -q -j 1 --shard 0/1 --db "$work/n.db")
printf 'fixed cost of one shard process: %.3f s CPU (%.1f%% of the single run)\n' "$cpu0" "$(echo "100 * $cpu0 / $cpu1" | bc -l)"
merge_db_bytes=0
printf '| shards N | sum of shard CPU (s) | / single-run CPU | merge wall (s) | / single-run wall |\n|---|---|---|---|---|\n'
for n in 1 2 8; do
  sum=0
  list=()
  for ((i = 0; i < n; i++)); do
    read -r c _ < <(measure "$exe" run "$work/c.yaml" -q -j 1 --shard "$i/$n" --db "$work/s$n-$i.db")
    sum=$(echo "$sum + $c" | bc -l)
    list+=("$work/s$n-$i.db")
  done
  read -r _ mw < <(measure "$exe" merge "$work/m$n.db" "${list[@]}")
  "$exe" compare "$work/single.db" "$work/m$n.db" --fail-on-regression >/dev/null
  printf '| %d | %.2f | %.3f | %.2f | %.3f |\n' "$n" "$sum" "$(echo "$sum / $cpu1" | bc -l)" "$mw" "$(echo "$mw / $wall1" | bc -l)"
  merge_db_bytes=$(stat -c %s "$work/m$n.db")
  rm -f "$work"/s$n-*.db* "$work/m$n.db"
done
printf 'merged database: %d bytes (%.0f bytes per evaluation)\n' "$merge_db_bytes" "$(echo "$merge_db_bytes / (16384 + $samples)" | bc -l)"
