# Shared by bench_security.sh (loopback) and bench_security_lab.sh (namespace link), sourced:
# median of numbers on stdin, and the plain/secure pairs of a benchmark. The caller defines
# run MODE DB (MODE plain|secure) printing "steps_per_s wall_s up_s", and WORK, SETS, NAME.
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# SETS pairs, the order alternating; each pair's verdicts compared; one table row per pair.
run_pairs() {
  local s ps pw pu ss sw su q
  printf '%-4s %-14s %-14s %-8s %-10s %-10s %-8s %-9s %-9s %-8s\n' set plain_steps/s secure_steps/s ratio plain_wall secure_wall ratio \
    plain_up secure_up ratio
  for s in $(seq "$SETS"); do
    if [ $((s % 2)) = 1 ]; then read -r ps pw pu < <(run plain "$WORK/p$s.db"); read -r ss sw su < <(run secure "$WORK/s$s.db")
    else read -r ss sw su < <(run secure "$WORK/s$s.db"); read -r ps pw pu < <(run plain "$WORK/p$s.db"); fi
    q="SELECT point_index, verdict, printf('%.17g', margin), fault FROM hil_runs ORDER BY point_index"
    diff <(sqlite3 "$WORK/p$s.db" "$q") <(sqlite3 "$WORK/s$s.db" "$q") >&2 ||
      { echo "$NAME: set $s: secure verdicts differ from plain (above: < plain, > secure)" >&2; exit 1; }
    awk -v s="$s" -v ps="$ps" -v ss="$ss" -v pw="$pw" -v sw="$sw" -v pu="$pu" -v su="$su" \
      'BEGIN { printf "%-4s %-14.0f %-14.0f %-8.3f %-10.2f %-10.2f %-8.2f %-9.2f %-9.2f %-8.2f\n", s, ps, ss, ss / ps, pw, sw, sw / pw, pu, su, su / pu }'
  done
  echo "load at end $(cut -d' ' -f1-3 /proc/loadavg)"
}
