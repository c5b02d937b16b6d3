#!/usr/bin/env bash
# Runs every libFuzzer target in fuzz/ for a bounded time under ASan+UBSan (issue 5).
#   scripts/fuzz.sh [SECONDS_PER_TARGET]      default 60
#   V2VLP_FUZZ_TARGETS="two_sample fleet_json" scripts/fuzz.sh 600   a subset
#   V2VLP_FUZZ_RUNS=1000000 scripts/fuzz.sh 600   the long run: stop a target after 1e6 inputs
# Configures a clang build in build-fuzz/ (installing clang from Debian when missing), builds the
# fuzz targets, runs each on a scratch copy of its seed corpus in fuzz/corpus/<name>/ (the
# committed corpus stays small), and prints the executions per target. Exits non-zero when any
# target crashes; the crashing inputs are kept in build-fuzz/crashes/ (reproduce one with
# build-fuzz/fuzz/<name>_fuzz build-fuzz/crashes/<file>).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
build="$here/build-fuzz"
targets=(${V2VLP_FUZZ_TARGETS:-solve_csv replay_csv fleet_json frame_matcher two_sample window_estimator})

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
cmake --build "$build" --target v2vlp_fuzz -j "$(nproc 2>/dev/null || echo 2)" >&2

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$here/scripts/sanitizer-suppressions.txt}"

mkdir -p "$build/crashes" "$build/logs"
failed=()
summary=""
for name in "${targets[@]}"; do
  exe="$build/fuzz/${name}_fuzz"
  [ -x "$exe" ] || { echo "fuzz: $name: not built (V2VLP_WITH_DDS off?)" >&2; failed+=("$name"); continue; }
  corpus="$build/corpus/$name"
  rm -rf "$corpus"
  mkdir -p "$corpus"
  cp "$here/fuzz/corpus/$name/"* "$corpus/"
  log="$build/logs/$name.log"
  echo "fuzz: $name for ${seconds} s" >&2
  status=0
  runs=()
  [ -z "${V2VLP_FUZZ_RUNS:-}" ] || runs=(-runs="$V2VLP_FUZZ_RUNS")
  "$exe" -max_total_time="$seconds" "${runs[@]}" -timeout=30 -print_final_stats=1 \
    -artifact_prefix="$build/crashes/$name-" "$corpus" >"$log" 2>&1 || status=$?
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
