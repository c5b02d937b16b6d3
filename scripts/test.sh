#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test; then the same
# under AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/.
#   scripts/test.sh            both configurations
#   V2VLP_NO_SANITIZE=1 scripts/test.sh   the plain build only
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc 2>/dev/null || echo 2)"

"$here/scripts/setup.sh" "$here/build"
echo "== tests (RelWithDebInfo) =="
ctest --test-dir "$here/build" --output-on-failure -j "$jobs" --timeout 600

if [ -z "${V2VLP_NO_SANITIZE:-}" ]; then
  # Benchmarks are not tests; the sanitizer build skips them.
  # RelWithDebInfo: the sanitizers catch the same faults, and the statistical tests stay fast.
  CMAKE_BUILD_TYPE=RelWithDebInfo "$here/scripts/setup.sh" "$here/build-asan" -DV2VLP_SANITIZE=ON -DV2VLP_BUILD_BENCH=OFF
  echo "== tests (ASan + UBSan) =="
  # new_delete_type_mismatch=0: Debian's Fast DDS 2.9 deletes some of its own objects through a
  # base of another size (RTPSWriter, StatisticsReaderImpl) whenever a DataWriter or DataReader
  # is deleted -- inside libfastrtps, not ours. The variables reach the child processes of the
  # multi-process tests too.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0 \
  LSAN_OPTIONS="suppressions=$here/scripts/sanitizer-suppressions.txt" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs" --timeout 900
fi
