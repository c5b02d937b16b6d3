#!/usr/bin/env bash
# Instructions per call of the speed benchmarks (bench/), counted by valgrind's callgrind. Unlike
# CPU time they do not drift with the machine's load or its hour, so two builds or two commits
# compare run to run; the benchmarks' own CPU times stay the figures that count (README,
# Benchmarks).
#
#   scripts/instructions.sh [BUILD_DIR] [--window-only]
#
# BUILD_DIR (default build/) must hold the benchmarks (scripts/setup.sh builds them). Prints a
# Markdown table on stdout: the tracked window update (WindowEstimator::update as the localization
# service runs it: compass and odometry modelled, readings merged per 50 ms) per call, 1 and 3
# photodiodes, the window slid by one sample and by 0.1 s; and, without --window-only, the whole
# localization pipeline over the urban replay (CompositeEstimator::add), 1 and 3 photodiodes,
# with the two-sample baselines (the service's default) and without them (the windowed estimator
# alone), and per neighbour-update; and the frame matcher in front of them over the same replay.
# About three minutes in all on the development machine. Installs valgrind when missing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$here/build"
window_only=0
for a in "$@"; do
  case "$a" in
    --window-only) window_only=1 ;;
    -h|--help) sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "instructions: unknown option $a" >&2; exit 2 ;;
    *) [ -d "$a" ] || { echo "instructions: no build directory $a" >&2; exit 2; }
       build="$(cd "$a" && pwd)" ;;
  esac
done
window_bench="$build/bench/v2vlp_bench_window"
service_bench="$build/bench/v2vlp_bench_service"
for b in "$window_bench" "$service_bench"; do
  [ -x "$b" ] || { echo "instructions: $b not found: build the benchmarks first (scripts/setup.sh $build)" >&2; exit 2; }
done
if ! command -v valgrind >/dev/null || ! command -v callgrind_annotate >/dev/null; then
  echo "instructions: installing valgrind" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends valgrind >&2
fi
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# count BENCH FILTER FUNCTION [CALLED]: "instructions calls" of FUNCTION (inclusive) while the
# benchmark runs, collected only inside FUNCTION; calls are CALLED's when given (called inside it).
# FUNCTION may name several, separated by '|': collected inside any of them.
count() {
  local out="$work/callgrind.out" toggles=() fns f
  rm -f "$out"
  IFS='|' read -r -a fns <<<"$3"
  for f in "${fns[@]}"; do toggles+=("--toggle-collect=$f(*"); done
  valgrind --tool=callgrind --callgrind-out-file="$out" --collect-atstart=no "${toggles[@]}" \
    "$1" --benchmark_filter="$2\$" --benchmark_min_time=0.05 >"$work/log" 2>&1 ||
    { echo "instructions: $1 failed under valgrind (log: $(tail -3 "$work/log"))" >&2; exit 1; }
  local total calls
  total="$(callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ {gsub(",", "", $1); print $1}')"
  calls="$(callgrind_annotate --inclusive=yes --tree=calling "$out" 2>/dev/null |
    grep -E ">.*${4:-$3}\(.*\([0-9,]+x\)" | head -1 | sed -E 's/.*\(([0-9,]+)x\).*/\1/' | tr -d ',')"
  echo "${total:-0} ${calls:-0}"
}

echo "| what | instructions | calls counted |"
echo "|---|---|---|"
for faces in 0 1; do
  for step in 1 10; do
    read -r total calls < <(count "$window_bench" "BM_WindowTrackSliding/multiface:$faces/nuisance:2/step:$step/merge_ms:50" \
      "v2vlp::WindowEstimator::update")
    per="n/a"
    [ "$calls" -gt 0 ] && per="$(awk -v t="$total" -v c="$calls" 'BEGIN {printf "%.0f k per update", t / c / 1e3}')"
    echo "| tracked window update, $([ $faces = 1 ] && echo "3 faces" || echo "1 PD"), slid by $([ $step = 1 ] && echo "one sample" || echo "0.1 s") | $per | $calls |"
  done
done
if [ $window_only = 0 ]; then
  for two_sample in 1 0; do
    for faces in 0 1; do
      filter="BM_ServicePipelineUrban/multiface:$faces/two_sample:$two_sample/unaligned:0/iterations:1"
      # The neighbour-updates: the benchmark's counter is a rate; here they are the calls of
      # estimate_window (one per update).
      read -r total updates < <(count "$service_bench" "$filter" "v2vlp::participants::CompositeEstimator::add" \
        "v2vlp::participants::WindowPoseEstimator::estimate_window")
      per=""
      [ "$updates" -gt 0 ] && per="$(awk -v t="$total" -v u="$updates" 'BEGIN {printf ", %.0f k per neighbour-update", t / u / 1e3}')"
      echo "| localization pipeline, urban replay, $([ $faces = 1 ] && echo "3 faces" || echo "1 PD"), $([ $two_sample = 1 ] && echo "with the two-sample baselines" || echo "window estimator alone") | $(awk -v t="$total" 'BEGIN {printf "%.3f billion", t / 1e9}')$per | the whole replay |"
    done
  done
  # The FrameMatcher in front of the estimators (every beacon of every station, the ego's own
  # samples): not inside CompositeEstimator::add, so counted on its own.
  read -r total updates < <(count "$service_bench" "BM_ServicePipelineUrban/multiface:0/two_sample:0/unaligned:0/iterations:1" \
    "v2vlp::participants::FrameMatcher::add_beacon|v2vlp::participants::FrameMatcher::add_sample")
  echo "| frame matcher (add_beacon, add_sample), urban replay, 1 PD | $(awk -v t="$total" 'BEGIN {printf "%.1f million", t / 1e6}') | the whole replay |"
fi
