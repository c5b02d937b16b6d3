#!/usr/bin/env bash
# Runs every libFuzzer target in fuzz/ for a bounded time under ASan+UBSan (issue 5).
#   scripts/fuzz.sh [SECONDS_PER_TARGET]      default 60
#   V2VLP_FUZZ_TARGETS="two_sample fleet_json" scripts/fuzz.sh 600   a subset
#   V2VLP_FUZZ_RUNS=1000000 scripts/fuzz.sh 600   the long run: stop a target after 1e6 inputs
#   V2VLP_FUZZ_BUILD=build-asan scripts/fuzz.sh 60   targets already built in that tree (CI's
#                                                     sanitizer pass, scripts/test.sh)
#   V2VLP_FUZZ_JOBS=1 scripts/fuzz.sh             one target at a time (default: one per core)
# Configures a clang build in build-fuzz/ (installing clang from Debian when missing), builds the
# fuzz targets, runs each on a scratch copy of its seed corpus in fuzz/corpus/<name>/ (the
# committed corpus stays small), and prints the executions per target. Exits non-zero when any
# target crashes; the crashing inputs are kept in <build>/crashes/ (reproduce one with
# <build>/fuzz/<name>_fuzz <build>/crashes/<file>).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="${V2VLP_FUZZ_BUILD:-$here/build-fuzz}"
case "$build" in /*) ;; *) build="$here/$build" ;; esac
targets=(${V2VLP_FUZZ_TARGETS:-solve_csv replay_csv fleet_json frame_matcher two_sample window_estimator})
jobs="${V2VLP_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}"

if [ -n "${V2VLP_FUZZ_BUILD:-}" ]; then
  [ -f "$build/CMakeCache.txt" ] || { echo "fuzz: $build is not a configured build tree" >&2; exit 2; }
else
  if ! command -v clang++ >/dev/null || ! dpkg-query -W -f='${Status}' libclang-rt-14-dev 2>/dev/null | grep -q "install ok installed"; then
    echo "fuzz: installing clang (libFuzzer and the sanitizer runtimes come with it)" >&2
    sudo_cmd=()
    [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
    export DEBIAN_FRONTEND=noninteractive
    "${sudo_cmd[@]}" apt-get update -qq
    "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev libclang-common-14-dev >&2
  fi
  mkdir -p "$build"
  # The whole tree with ASan+UBSan and coverage instrumentation; only the fuzz targets are built.
  CC=clang CXX=clang++ cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DV2VLP_BUILD_FUZZ=ON -DV2VLP_SANITIZE=ON -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link \
    -DV2VLP_WITH_SUMO=OFF -DV2VLP_BUILD_BENCH=OFF >"$build/configure.log" 2>&1 ||
    { cat "$build/configure.log" >&2; exit 2; }
fi
cmake --build "$build" --target v2vlp_fuzz -j "$jobs" >&2

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/scripts/sanitizer-suppressions.txt}"

mkdir -p "$build/crashes" "$build/logs" "$build/status"
# One target: exit status and final statistics into $build/status/<name>.
run_target() {
  local name="$1" exe="$build/fuzz/${1}_fuzz" corpus="$build/corpus/$1" log="$build/logs/$1.log" status=0
  local runs=()
  [ -z "${V2VLP_FUZZ_RUNS:-}" ] || runs=(-runs="$V2VLP_FUZZ_RUNS")
  rm -rf "$corpus"
  mkdir -p "$corpus"
  cp "$here/fuzz/corpus/$name/"* "$corpus/"
  "$exe" -max_total_time="$seconds" "${runs[@]}" -timeout=30 -print_final_stats=1 \
    -artifact_prefix="$build/crashes/$name-" "$corpus" >"$log" 2>&1 || status=$?
  echo "$status" >"$build/status/$name"
}
failed=()
running=0
for name in "${targets[@]}"; do
  rm -f "$build/status/$name"
  [ -x "$build/fuzz/${name}_fuzz" ] || { echo "fuzz: $name: not built (V2VLP_WITH_DDS off?)" >&2; failed+=("$name"); continue; }
  echo "fuzz: $name for ${seconds} s" >&2
  run_target "$name" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait || true

summary=""
for name in "${targets[@]}"; do
  [ -f "$build/status/$name" ] || continue
  status="$(cat "$build/status/$name")"
  log="$build/logs/$name.log"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)"
  if [ "$status" -ne 0 ]; then
    failed+=("$name")
    tail -n 40 "$log" >&2
    summary+="$(printf '%-18s %12s executions  CRASH (exit %s, see %s)' "$name" "${execs:-?}" "$status" "${log#"$here"/}")"$'\n'
  else
    summary+="$(printf '%-18s %12s executions  %8s/s  ok' "$name" "${execs:-?}" "${rate:-?}")"$'\n'
  fi
done

printf '\nfuzz: %s s per target\n%s' "$seconds" "$summary"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]} (crashing inputs in ${build#"$here"/}/crashes/)" >&2
  exit 1
fi
