#!/usr/bin/env bash
# Installs the Debian 12 packages v2vlp needs (only those missing), then configures and builds.
#   scripts/setup.sh [BUILD_DIR] [extra cmake args...]
# BUILD_DIR defaults to build/. Re-running is cheap: apt is skipped when nothing is missing.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${1:-$here/build}"
shift || true

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libboost-dev libboost-math-dev libboost-program-options-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  sumo sumo-tools
  gnuplot-nox
  openssl
)
# More for one configuration (scripts/test.sh's sanitizer pass: clang and its runtimes).
packages+=(${V2VLP_EXTRA_PACKAGES:-})
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing missing Debian packages: ${missing[*]}" >&2
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# SUMO's tools look for their data through SUMO_HOME.
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"

jobs="$(nproc 2>/dev/null || echo 2)"
# RelWithDebInfo with line tables only (-g1): backtraces, sanitizer reports and profilers still
# name file and line, and the build takes a quarter less time than with full debug information
# (-g, for a debugger's variables: pass -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g -DNDEBUG").
# Unity batches (V2VLP_UNITY_BUILD, CMakeLists.txt): a full build in about a third less CPU time;
# pass -DV2VLP_UNITY_BUILD=OFF for a tree where single files are edited and rebuilt often.
cmake -S "$here" -B "$build_dir" -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-RelWithDebInfo}" \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG" -DV2VLP_UNITY_BUILD=ON "$@" >&2
cmake --build "$build_dir" -j "$jobs" >&2
