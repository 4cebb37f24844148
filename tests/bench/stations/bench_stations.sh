#!/usr/bin/env bash
# Rig stations benchmark (issue 19, docs/hil.md "Several rig stations"): hil points per second
# with 1, 2 and 3 local stations in one script, lockstep, the demo's rig settings and manoeuvres
# (tests/stations/stations.yaml.in: pitch step, doublet, sweep at 200 Hz; each point ~19 k plant
# steps over three runs). Each set runs the three station counts (order 1,2,3 then 3,2,1 in the
# next set); each run is a whole `clearance run` of N random points. Per run: wall time, points
# per second, the ratio to the 1-station run of the same set, the CPU of the whole run (clearance
# and its rig nodes: bash `times` of the reaped children) and the CPU of each station's rig-plant
# + rig-scas (sampled from /proc every 0.2 s while they run: the last 0.2 s of a node may be
# missed), plus each station's points (stage summary) and busy time (the stored runs' wall_s).
#
#   tests/bench/stations/bench_stations.sh [--build DIR] [--points N] [--sets N] [--work DIR]
# Loopback only (the project profile). Bounded: at most 3 sets, 60 points, each run 10 min.
set -euo pipefail
SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
BUILD="$SRC/build" POINTS=18 SETS=2 WORK=""
usage() { echo "usage: bench_stations.sh [--build DIR] [--points 3..60] [--sets 1..3] [--work DIR]" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --build) BUILD="$2"; shift 2 ;;
    --points) POINTS="$2"; shift 2 ;;
    --sets) SETS="$2"; shift 2 ;;
    --work) WORK="$2"; shift 2 ;;
    *) usage ;;
  esac
done
[[ "$POINTS" =~ ^[0-9]+$ ]] && [ "$POINTS" -ge 3 ] && [ "$POINTS" -le 60 ] || usage
[[ "$SETS" =~ ^[0-9]+$ ]] && [ "$SETS" -ge 1 ] && [ "$SETS" -le 3 ] || usage
CL="$BUILD/clearance/cli/clearance"
[ -x "$CL" ] || { echo "bench_stations: no $CL (build first)" >&2; exit 1; }
command -v sqlite3 >/dev/null || { echo "bench_stations: needs sqlite3" >&2; exit 1; }
WORK="${WORK:-$(mktemp -d /tmp/bench-stations.XXXXXX)}"
mkdir -p "$WORK"
export FASTRTPS_DEFAULT_PROFILES_FILE="$SRC/deploy/dds/profiles.xml"
unset CLEARRIG_SECURITY_DIR
HZ="$(getconf CLK_TCK)"

# The campaign with $2 stations on fixed domains 211.. (this benchmark runs alone).
campaign() {
  sed -e "s/POINTS/$POINTS/" "$SRC/tests/stations/stations.yaml.in" > "$1"
  if [ "$2" -gt 1 ]; then
    echo "  stations:" >> "$1"
    for k in $(seq 1 "$2"); do echo "    - {name: s$k, domain: $((210 + k))}" >> "$1"; done
  else
    echo "  domain: 211" >> "$1"
  fi
}

# CPU ticks of every rig node by its --domain, sampled until $1 exits; prints "domain ticks".
# The nodes are children of clearance, itself the child of timeout ($1).
sample_nodes() {
  local run=$1 cl
  declare -A last
  while kill -0 "$run" 2>/dev/null; do
    cl="$(pgrep -P "$run" -x clearance | head -1 || true)"
    for p in $( [ -n "$cl" ] && { pgrep -P "$cl" -x rig-plant; pgrep -P "$cl" -x rig-scas; } ); do
      local dom st
      dom="$( { tr '\0' ' ' < "/proc/$p/cmdline"; } 2>/dev/null | sed -n 's/.*--domain \([0-9]*\).*/\1/p')" || continue
      st="$(cut -d' ' -f14,15 "/proc/$p/stat" 2>/dev/null)" || continue
      [ -n "$dom" ] && [ -n "$st" ] && last["$p"]="$dom $(( ${st% *} + ${st#* } ))"
    done
    sleep 0.2
  done
  for p in "${!last[@]}"; do echo "${last[$p]}"; done | awk '{t[$1] += $2} END {for (d in t) print d, t[d]}' | sort
}

declare -A ROW
printf '%-4s %-9s %8s %10s %9s %9s  %s\n' set stations wall_s points/s vs_1 cpu_s "per station: cpu_s, points, busy_s"
for set in $(seq 1 "$SETS"); do
  order="1 2 3"; [ $((set % 2)) -eq 0 ] && order="3 2 1"
  for n in $order; do
    c="$WORK/c$n.yaml"; db="$WORK/s$set-n$n.db"
    campaign "$c" "$n"
    rm -f "$db"
    t0=$(date +%s.%N)
    times > "$WORK/times"  # in this shell (a pipe or $(...) would report a subshell's children)
    read -r cu0 cs0 < <(tail -1 "$WORK/times" | awk '{gsub(/[ms]/, " "); print $1 * 60 + $2, $3 * 60 + $4}')
    timeout 600 "$CL" run "$c" --db "$db" --quiet > "$WORK/s$set-n$n.log" 2>&1 & run=$!
    sample_nodes "$run" > "$WORK/s$set-n$n.cpu"
    wait "$run" || { tail "$WORK/s$set-n$n.log"; echo "bench_stations: run failed" >&2; exit 1; }
    t1=$(date +%s.%N)
    times > "$WORK/times"
    read -r cu1 cs1 < <(tail -1 "$WORK/times" | awk '{gsub(/[ms]/, " "); print $1 * 60 + $2, $3 * 60 + $4}')
    stored="$(sqlite3 "$db" "SELECT count(*) FROM hil_runs WHERE verdict != 'rig_fault'")"
    [ "$stored" = "$POINTS" ] || { echo "bench_stations: $stored of $POINTS points flown" >&2; exit 1; }
    wall="$(echo "$t1 - $t0" | bc -l)"
    rate="$(echo "$POINTS / $wall" | bc -l)"
    cpu="$(echo "$cu1 + $cs1 - $cu0 - $cs0" | bc -l)"
    per=""
    for k in $(seq 1 "$n"); do
      dom=$((210 + k)); name="s$k"; [ "$n" = 1 ] && name=rig
      ticks="$(awk -v d="$dom" '$1 == d {print $2}' "$WORK/s$set-n$n.cpu")"
      q="FROM stages, json_each(stages.summary, '\$.stations') WHERE stages.name = 'hil_random' AND json_extract(value, '\$.name') = '$name'"
      pts="$(sqlite3 "$db" "SELECT json_extract(value, '\$.points') $q")"
      busy="$(sqlite3 "$db" "SELECT sum(json_extract(r.value, '\$.wall_s')) FROM hil_runs, json_each(hil_runs.details, '\$.runs') r WHERE station = '$name'")"
      per="$per $name: $(echo "${ticks:-0} / $HZ" | bc -l | xargs printf '%.1f'), $pts, $(printf '%.1f' "${busy:-0}");"
    done
    ROW[$n]="$wall|$rate|$cpu|$per"
  done
  for n in 1 2 3; do  # the ratio to this set's 1-station run
    IFS='|' read -r wall rate cpu per <<<"${ROW[$n]}"
    IFS='|' read -r _ base _ _ <<<"${ROW[1]}"
    printf '%-4s %-9s %8.2f %10.3f %9.2f %9.1f %s\n' "$set" "$n" "$wall" "$rate" "$(echo "$rate / $base" | bc -l)" "$cpu" "$per"
  done
done
echo "work dir: $WORK"
