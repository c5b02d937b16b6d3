#!/usr/bin/env bash
# Regenerates every scenarios/<name>/<name>.net.xml from its plain-XML nodes and edges with
# netconvert (Debian package `sumo`), then checks that each .sumocfg loads and runs.
#   scripts/build_scenarios.sh [NAME...]     default: every scenario under scenarios/
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# SUMO finds its XML schemas through SUMO_HOME (Debian installs them here).
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"
command -v netconvert >/dev/null || { echo "build_scenarios: netconvert not found (install the Debian package sumo)" >&2; exit 1; }
command -v sumo >/dev/null || { echo "build_scenarios: sumo not found (install the Debian package sumo)" >&2; exit 1; }

names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for d in "$here"/scenarios/*/; do
    n="$(basename "$d")"
    [ -f "$d/$n.nod.xml" ] && names+=("$n")
  done
fi

for n in "${names[@]}"; do
  dir="$here/scenarios/$n"
  [ -f "$dir/$n.nod.xml" ] && [ -f "$dir/$n.edg.xml" ] || { echo "build_scenarios: $dir lacks $n.nod.xml or $n.edg.xml" >&2; exit 1; }
  echo "build_scenarios: $n" >&2
  # No turnarounds at dead ends: the routes say where each car goes. Offsets stay at zero so
  # that SUMO coordinates equal the plain-XML coordinates (metres, x east, y north). Turns through
  # junctions follow 20-point curves instead of SUMO's default 5: a car's heading then changes
  # smoothly as a real car's does, not in steps of several degrees at each polyline vertex.
  (cd "$dir" && netconvert --node-files "$n.nod.xml" --edge-files "$n.edg.xml" \
      --output-file "$n.net.xml" --no-turnarounds true --offset.disable-normalization true \
      --junctions.internal-link-detail 20 \
      --no-warnings true >/dev/null)
  # Smoke run: the routes must be valid on the new network.
  (cd "$dir" && sumo -c "$n.sumocfg" --no-warnings true --duration-log.statistics false >/dev/null)
done
