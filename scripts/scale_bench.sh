#!/usr/bin/env bash
# The scale benchmark: the real deployment's processes on a generated scenario of N cars
# (scripts/make_scale_scenario.sh): one `v2vlp bridge` (libsumo) publishing every car's beacons,
# photodiode samples and truth over DDS, and one LocalizationService per car, spread over
# --processes `v2vlp localizer --station-ids` processes. Per N it reports the wall time per
# simulated second, peak memory (RSS) and CPU time per process, DDS samples published per second
# and poses per second, as one row of a Markdown table on stdout (progress and logs on stderr and
# in OUT/N/).
#
#   scripts/scale_bench.sh [options]
#     --v2vlp PATH          the v2vlp executable (default: build/app/v2vlp)
#     --vehicles "N ..."    scenario sizes (default: "100 500 1000")
#     --warmup S            simulated seconds before the measurement: cars inserted, windows filled (default 3)
#     --duration S          simulated seconds measured after the warm-up (default 5)
#     --processes K         localizer processes; the cars' services split evenly (default 2)
#     --discovery MODE      simple (multicast, the default profile) | server (a Fast DDS Discovery
#                           Server, `fastdds discovery` from fastdds-tools, on 127.0.0.1:11811)
#     --localizer-args "..."  more options for every `v2vlp localizer` (e.g. --all-beacons)
#     --domain D            DDS domain (default: derived from this script's pid)
#     --out DIR             scenarios, fleet files and logs (default: a fresh temporary directory)
#     --check               fail unless every row has cars, beacons, samples and a memory figure
#                           (the CI smoke test; no timing is judged)
#
# The fleet file the localizers need comes from a first run of the bridge without DDS
# (--no-dds --csv-out) over the same simulated time: the same seed gives the same cars and
# station ids. That run's figures are the bridge's own cost (SUMO, optics, CSV files) and are
# reported too (bridge_alone_wall_per_sim_s).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"

v2vlp="$here/build/app/v2vlp"
vehicles="100 500 1000"
warmup=3
duration=5
processes=2
discovery=simple
domain=$(( ($$ * 7) % 233 ))
out=""
check=0
localizer_args=""
while [ $# -gt 0 ]; do
  case "$1" in
    --v2vlp) v2vlp="$2"; shift 2 ;;
    --vehicles) vehicles="$2"; shift 2 ;;
    --warmup) warmup="$2"; shift 2 ;;
    --duration) duration="$2"; shift 2 ;;
    --processes) processes="$2"; shift 2 ;;
    --discovery) discovery="$2"; shift 2 ;;
    --domain) domain="$2"; shift 2 ;;
    --localizer-args) localizer_args="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --check) check=1; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "scale_bench: unknown option $1 (--help)" >&2; exit 2 ;;
  esac
done
[ -x "$v2vlp" ] || { echo "scale_bench: $v2vlp is not an executable (--v2vlp PATH)" >&2; exit 2; }
[[ "$processes" =~ ^[1-9][0-9]*$ ]] || { echo "scale_bench: --processes must be a positive integer" >&2; exit 2; }
case "$discovery" in
  simple) profile=v2vlp_participant ;;
  server) profile=v2vlp_participant_discovery_client
          command -v fastdds >/dev/null || { echo "scale_bench: fastdds not found (Debian package fastdds-tools)" >&2; exit 2; } ;;
  *) echo "scale_bench: --discovery simple|server" >&2; exit 2 ;;
esac
[ -n "$out" ] || out="$(mktemp -d)"
mkdir -p "$out"

pids=()
cleanup() {
  for p in "${pids[@]}"; do
    for c in $(pgrep -P "$p" fast-discovery 2>/dev/null); do kill -INT "$c" 2>/dev/null || true; done
    kill -INT "$p" 2>/dev/null || true
  done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap cleanup EXIT

# The value of key=... on the last line of FILE that contains MARK.
field() { grep -- "$2" "$1" | tail -1 | tr ' ' '\n' | sed -n "s/^$3=//p"; }
# Loopback bytes so far (received + sent), from /proc/net/dev: discovery traffic, roughly (the
# host's other processes count too).
lo_bytes() { awk '$1 == "lo:" { print $2 + $10 }' /proc/net/dev; }
# UDP datagrams the host dropped for a full socket receive buffer so far (/proc/net/snmp).
udp_rcvbuf_errors() { awk '$1 == "Udp:" && $2 ~ /^[0-9]/ { print $6 }' /proc/net/snmp; }
now() { date +%s.%N; }
elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
# Waits until FILE contains TEXT or the process PID ends (then fails).
wait_for() {
  while ! grep -q -- "$2" "$1" 2>/dev/null; do
    kill -0 "$3" 2>/dev/null || { echo "scale_bench: process $3 ended before \"$2\" (see $1)" >&2; tail -5 "$1" >&2; return 1; }
    sleep 0.2
  done
}

total=$(awk -v w="$warmup" -v d="$duration" 'BEGIN { print w + d }')
echo "| cars | processes | discovery | wall s / sim s | bridge alone wall s / sim s | bridge peak RSS MiB | localizer peak RSS MiB (max) | bridge CPU s / sim s | localizers CPU s / sim s | beacons/s | photodiode samples/s | truth rows/s | poses/s | samples delivered | UDP receive-buffer drops | localizer start s | discovery s | loopback MB until discovered |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
status=0
for n in $vehicles; do
  dir="$out/$n"
  mkdir -p "$dir"
  "$here/scripts/make_scale_scenario.sh" "$n" "$out/scenarios"
  scenario="$out/scenarios/scale$n.sumocfg"

  echo "scale_bench: $n cars: bridge alone (no DDS), $total s simulated, for the fleet file" >&2
  "$v2vlp" bridge --scenario "$scenario" --no-dds --csv-out "$dir/replay" --duration "$total" --warmup "$warmup" \
      2> "$dir/bridge_alone.log"
  alone_wall=$(field "$dir/bridge_alone.log" "measured" wall_s)
  alone_sim=$(field "$dir/bridge_alone.log" "measured" sim_s)
  stations=$(($(wc -l < "$dir/replay/stations.csv") - 1))

  server_pid=""
  if [ "$discovery" = server ]; then
    fastdds discovery -i 0 -l 127.0.0.1 -p 11811 > "$dir/discovery_server.log" 2>&1 &
    server_pid=$!
    pids+=("$server_pid")
    sleep 1
  fi

  # Stations 1..stations in `processes` contiguous ranges.
  lo0_bytes=$(lo_bytes)
  t_start=$(now)
  loc_pids=()
  for ((k = 0; k < processes; ++k)); do
    first=$((1 + k * stations / processes)); last=$(((k + 1) * stations / processes))
    [ "$first" -le "$last" ] || continue
    "$v2vlp" localizer --fleet "$dir/replay/fleet.json" --station-ids "$first-$last" --domain "$domain" \
        --participant-profile "$profile" $localizer_args 2> "$dir/localizer_$k.log" &
    loc_pids+=($!)
    pids+=($!)
  done
  for ((k = 0; k < ${#loc_pids[@]}; ++k)); do wait_for "$dir/localizer_$k.log" "services on" "${loc_pids[$k]}"; done
  t_running=$(now)

  echo "scale_bench: $n cars: ${#loc_pids[@]} localizer processes up after $(elapsed "$t_start" "$t_running") s; bridge over DDS, $total s simulated" >&2
  "$v2vlp" bridge --scenario "$scenario" --duration "$total" --warmup "$warmup" --domain "$domain" \
      --participant-profile "$profile" --wait-for-readers "$stations" 2> "$dir/bridge.log" &
  bridge_pid=$!
  pids+=("$bridge_pid")
  wait_for "$dir/bridge.log" "discovery:" "$bridge_pid"
  lo1_bytes=$(lo_bytes)
  udp0=$(udp_rcvbuf_errors)
  # Progress: the bridge's lines, every few seconds.
  while kill -0 "$bridge_pid" 2>/dev/null; do
    sleep 5
    line=$(grep "s simulated" "$dir/bridge.log" | tail -1 || true)
    [ -z "$line" ] || echo "scale_bench: $n cars: ${line#v2vlp bridge: }" >&2
  done
  wait "$bridge_pid" || { echo "scale_bench: the bridge failed (see $dir/bridge.log)" >&2; tail -5 "$dir/bridge.log" >&2; exit 1; }
  # Samples still queued reach the services now.
  sleep 2
  udp1=$(udp_rcvbuf_errors)
  for p in "${loc_pids[@]}"; do kill -INT "$p"; done
  for p in "${loc_pids[@]}"; do wait "$p" || { echo "scale_bench: a localizer failed" >&2; exit 1; }; done
  if [ -n "$server_pid" ]; then
    # `fastdds discovery` is a wrapper that waits for its server child: stop the child.
    for c in $(pgrep -P "$server_pid"); do kill -INT "$c" 2>/dev/null || true; done
    kill -INT "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
  pids=()

  b="$dir/bridge.log"
  sim=$(field "$b" measured sim_s); wall=$(field "$b" measured wall_s)
  cars=$(field "$b" measured vehicles)
  beacons=$(field "$b" measured beacons); samples=$(field "$b" measured samples); truths=$(field "$b" measured truths)
  bridge_rss=$(field "$b" measured peak_rss_mib); bridge_cpu=$(field "$b" measured cpu_s)
  # The whole run's totals (warm-up included) for what the services received.
  published=$(sed -n 's/.* beacons, \([0-9]*\) photodiode samples.*/\1/p' "$b" | tail -1)
  bridge_wall_all=$(sed -n 's/.* s after \([0-9.e+-]*\) s:.*/\1/p' "$b" | tail -1)
  loc_rss=0; loc_cpu=0; poses=0; received=0
  for ((k = 0; k < ${#loc_pids[@]}; ++k)); do
    f="$dir/localizer_$k.log"
    loc_rss=$(awk -v a="$loc_rss" -v b="$(field "$f" totals peak_rss_mib)" 'BEGIN { print (b > a ? b : a) }')
    loc_cpu=$(awk -v a="$loc_cpu" -v b="$(field "$f" totals cpu_s)" 'BEGIN { print a + b }')
    poses=$((poses + $(field "$f" totals poses)))
    received=$((received + $(field "$f" totals samples_received)))
  done
  # Discovery: from the bridge's participant to every service's readers matched by its writers.
  discovery_s=$(sed -n 's/.*discovery: .* after \([0-9.e+-]*\) s$/\1/p' "$b" | tail -1)
  awk -v n="$cars" -v k="${#loc_pids[@]}" -v disc="$discovery" -v sim="$sim" -v wall="$wall" \
      -v asim="$alone_sim" -v awall="$alone_wall" -v brss="$bridge_rss" -v lrss="$loc_rss" \
      -v bcpu="$bridge_cpu" -v lcpu="$loc_cpu" -v total="$total" -v ball="$bridge_wall_all" \
      -v beacons="$beacons" -v samples="$samples" -v truths="$truths" -v poses="$poses" \
      -v received="$received" -v published="$published" -v start="$(elapsed "$t_start" "$t_running")" \
      -v discs="$discovery_s" -v udpdrops="$((udp1 - udp0))" -v lomb="$(awk -v a="$lo0_bytes" -v b="$lo1_bytes" 'BEGIN { printf "%.1f", (b - a) / 1e6 }')" \
      'function r(x, d) { return sprintf("%." d "f", x) }
       BEGIN {
         if (sim <= 0 || wall <= 0) { print "| " n " | " k " | " disc " | (no measurement) |"; exit }
         printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n",
           n, k, disc, r(wall / sim, 2), (asim > 0 ? r(awall / asim, 2) : "-"), r(brss, 0), r(lrss, 0),
           r(bcpu / total, 2), r(lcpu / total, 2), r(beacons / wall, 0), r(samples / wall, 0), r(truths / wall, 0),
           r(poses / ball, 0), (published > 0 ? r(100 * received / published, 1) "%" : "-"), udpdrops, start, discs, lomb
       }'
  if [ "$check" = 1 ]; then
    for v in cars beacons samples truths bridge_rss loc_rss; do
      awk -v x="${!v}" 'BEGIN { exit !(x > 0) }' || { echo "scale_bench: check: $v = ${!v} for $n cars" >&2; status=1; }
    done
    [ "$received" -gt 0 ] || { echo "scale_bench: check: the services received no photodiode sample ($n cars)" >&2; status=1; }
  fi
done
exit $status
