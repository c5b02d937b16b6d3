#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, and runs the main job.
#   scripts/run.sh [v2vlp demo options...]     (defaults: --out out/demo)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh" "$here/build"
if [ $# -eq 0 ]; then set -- --out "$here/out/demo"; fi
exec "$here/build/app/v2vlp" demo "$@"
