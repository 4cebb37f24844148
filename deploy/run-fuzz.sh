#!/usr/bin/env bash
# Coverage-guided fuzzing of ClearRig's inputs (libFuzzer + ASan + UBSan), docs/ci.md "Fuzzing".
#   deploy/run-fuzz.sh [SECONDS]      run every harness for SECONDS each (default 60), one at a time
#   deploy/run-fuzz.sh --replay       run every harness once over its committed corpus
#   deploy/run-fuzz.sh --ci [SECONDS] what .ci/run runs (docs/ci.md "Sanitizers"): --replay, then
#                                     every harness SECONDS each (default 10), then the ASan+UBSan
#                                     unit tests of the same build (test_db, test_campaign,
#                                     test_web_api; halt_on_error=1)
#   options: --build-dir DIR (default build-fuzz), --only HARNESS (repeatable), --jobs N (build, 2)
# Installs clang and libfuzzer-14-dev when missing (and the project's packages, deploy/setup.sh),
# configures DIR with clang and -DCLEARRIG_FUZZ=ON, builds the harnesses of tests/fuzz/ and runs
# them. Fuzzing works on a copy of each corpus (DIR/fuzz-work/<harness>/corpus): the committed
# corpus is never written. Exits 1 on any crash, sanitizer report or harness finding and prints
# the reproducer path (rerun it with: DIR/tests/fuzz/<harness> <reproducer>).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="$here/build-fuzz"
seconds=60
replay=0
ci=0
with_tests=0
jobs=2
asan_tests=(test_db test_campaign test_web_api)
only=()
harnesses=(fuzz_campaign fuzz_http_api fuzz_query fuzz_dds_messages fuzz_db_reader)
while [ $# -gt 0 ]; do
  case "$1" in
    --replay) replay=1; shift ;;
    --ci) ci=1; seconds=10; shift ;;
    --build-dir) build_dir="$(realpath -m "$2")"; shift 2 ;;
    --only) only+=("$2"); shift 2 ;;
    --jobs) jobs="$2"; shift 2 ;;
    --with-tests) with_tests=1; shift ;;  # --ci's first step: build the ASan unit tests too
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    [0-9]*) seconds="$1"; shift ;;
    *) echo "run-fuzz.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ ${#only[@]} -eq 0 ] || harnesses=("${only[@]}")
if [ "$ci" -eq 1 ]; then  # --ci: the replay, then a short run, then the ASan unit tests
  "$0" --replay --build-dir "$build_dir" --jobs "$jobs" --with-tests
  "$0" "$seconds" --build-dir "$build_dir" --jobs "$jobs"
  echo "run-fuzz: ASan+UBSan unit tests: ${asan_tests[*]}" >&2
  export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:detect_leaks=1"
  export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1"
  cd "$build_dir"
  exec ctest --output-on-failure --no-tests=error --timeout 600 -R "^($(IFS='|'; echo "${asan_tests[*]}"))\$"
fi

# Packages: the project's own (quiet when present), then the fuzzing toolchain.
"$here/deploy/setup.sh" --no-build
missing=()
for p in clang libfuzzer-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "run-fuzz: installing ${missing[*]}" >&2
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Configure (once) and build the harnesses only. -O1 with line tables: fast to build, still
# symbolized; the normal build (build/) is not touched.
# The tests are configured (not built unless asked): the ASan unit tests of --ci are targets of
# this same build, so the instrumented libraries are compiled once for both.
if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  launcher=()
  if command -v ccache >/dev/null 2>&1; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  fi
  cmake -S "$here" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -gline-tables-only" "-DCMAKE_C_FLAGS_DEBUG=-O1 -gline-tables-only" \
    -DCLEARRIG_FUZZ=ON -DCLEARRIG_BUILD_TESTS=ON -DCLEARRIG_BUILD_BENCH=OFF -DCLEARRIG_WERROR=OFF \
    "${launcher[@]}" >/dev/null
fi
targets=("${harnesses[@]}")
if [ "$with_tests" -eq 1 ]; then
  # A build-fuzz/ configured by an older run-fuzz.sh has the tests off.
  grep -q '^CLEARRIG_BUILD_TESTS:BOOL=ON' "$build_dir/CMakeCache.txt" || cmake "$build_dir" -DCLEARRIG_BUILD_TESTS=ON >/dev/null
  targets+=("${asan_tests[@]}")
fi
log="$build_dir/fuzz-build.log"
if ! cmake --build "$build_dir" -j "$jobs" --target "${targets[@]}" >"$log" 2>&1; then
  grep -E -B2 -A8 'error|FAILED' "$log" | head -80 >&2
  echo "run-fuzz: build failed (full log: $log)" >&2
  exit 1
fi

export ASAN_OPTIONS="${ASAN_OPTIONS:-halt_on_error=1:abort_on_error=1:detect_leaks=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:abort_on_error=1:print_stacktrace=1}"
fuzz_dir="$here/tests/fuzz"
status=0
summary=()
for h in "${harnesses[@]}"; do
  bin="$build_dir/tests/fuzz/$h"
  corpus="$fuzz_dir/corpus/$h"
  work="$build_dir/fuzz-work/$h"
  mkdir -p "$work/artifacts"
  hlog="$work/$( [ "$replay" -eq 1 ] && echo replay || echo fuzz ).log"
  start=$(date +%s)
  if [ "$replay" -eq 1 ]; then
    # Each committed input once, as a reproducer (no mutation).
    mapfile -t inputs < <(find "$corpus" -type f | sort)
    set +e
    "$bin" -artifact_prefix="$work/artifacts/" -rss_limit_mb=2048 -timeout=30 "${inputs[@]}" >"$hlog" 2>&1
    rc=$?
    set -e
    what="${#inputs[@]} inputs"
  else
    rm -rf "$work/corpus"
    cp -r "$corpus" "$work/corpus"
    # One fuzzing process (-jobs=1 -workers=1: libFuzzer runs it as a child writing
    # fuzz-0.log in the current directory, then copies that log into ours).
    set +e
    dict=()
    [ ! -f "$fuzz_dir/$h.dict" ] || dict=(-dict="$fuzz_dir/$h.dict")
    (cd "$work" && "$bin" -max_total_time="$seconds" -workers=1 -jobs=1 "${dict[@]}" \
      -artifact_prefix="$work/artifacts/" -rss_limit_mb=2048 \
      -timeout=10 -max_len=65536 -print_final_stats=1 "$work/corpus") >"$hlog" 2>&1
    rc=$?
    set -e
    execs=$(grep -a 'stat::number_of_executed_units' "$hlog" | awk '{print $2}' | tail -1)
    rate=$(grep -a 'stat::average_exec_per_sec' "$hlog" | awk '{print $2}' | tail -1)
    what="${execs:-?} execs, ${rate:-?}/s, corpus $(find "$work/corpus" -type f | wc -l) files"
  fi
  took=$(( $(date +%s) - start ))
  if [ "$rc" -ne 0 ]; then
    status=1
    repro=$(grep -a -o 'Test unit written to [^ ]*' "$hlog" | sed 's/Test unit written to //' | tail -1)
    [ -n "$repro" ] || repro=$(grep -a -o 'Running: [^ ]*' "$hlog" | sed 's/Running: //' | tail -1)
    grep -a -E 'ERROR: |runtime error|fuzz_[a-z_]+: |SUMMARY' "$hlog" | head -8 >&2 || true
    echo "run-fuzz: $h FAILED (exit $rc); reproducer: ${repro:-?}; log: $hlog" >&2
    summary+=("$h: FAILED after ${took}s ($what); reproducer ${repro:-?}")
  else
    summary+=("$h: ok, ${took}s, $what")
  fi
done
printf 'run-fuzz: %s\n' "${summary[@]}"
exit "$status"
