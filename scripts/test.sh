#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test; then the libraries
# and their tests again under AddressSanitizer + UndefinedBehaviorSanitizer in build-asan/ (less
# the few tests listed below, whose code the sanitizers already see through shorter ones).
#   scripts/test.sh            both configurations
#   V2VLP_NO_SANITIZE=1 scripts/test.sh   the plain build only
#   V2VLP_SANITIZE_ALL=1 scripts/test.sh  the sanitizer pass runs every test too
#   V2VLP_FUZZ_SECONDS=60 scripts/test.sh each fuzz target that long (default 30)
# Both passes start the longest tests first (their COST properties in tests/*/CMakeLists.txt),
# so that one of them does not run alone on one core at the end.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
jobs="$(nproc 2>/dev/null || echo 2)"

"$here/scripts/setup.sh" "$here/build"
echo "== tests (RelWithDebInfo) =="
ctest --test-dir "$here/build" --output-on-failure -j "$jobs" --timeout 600

if [ -z "${V2VLP_NO_SANITIZE:-}" ]; then
  # Benchmarks are not tests; the sanitizer build skips them.
  # RelWithDebInfo: the sanitizers catch the same faults, and the statistical tests stay fast.
  # -g1 (line tables only): the sanitizers' reports still name file and line, and the build
  # skips the full debug information, a good part of its compile time.
  # The libraries and their tests (real Fast DDS participants and real SUMO among them), without
  # the `v2vlp` executable and the tests that run it as a child process: those add the CLI's glue
  # and DDS discovery between processes, which the plain pass above runs, and cost a good part of
  # this pass's build and test time.
  # clang, with libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link): the fuzz targets
  # of fuzz/ are built in this same tree and run after its tests, instead of a third build.
  V2VLP_EXTRA_PACKAGES="clang libclang-rt-14-dev libclang-common-14-dev" CC=clang CXX=clang++ \
  CMAKE_BUILD_TYPE=RelWithDebInfo "$here/scripts/setup.sh" "$here/build-asan" -DV2VLP_SANITIZE=ON -DV2VLP_BUILD_BENCH=OFF \
    -DV2VLP_BUILD_APP=OFF -DV2VLP_BUILD_FUZZ=ON -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link \
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1 -DNDEBUG"
  echo "== tests (ASan + UBSan) =="
  # Not run under the sanitizers (the plain pass above runs them), because each repeats code
  # that shorter tests already run under the sanitizers:
  #  - WindowNoisy.EmpiricalCovariance...: thousands of draws through the window estimator,
  #    checking statistics; WindowNoiseless, WindowCompassNoise and WindowSnapshot run the same
  #    code on fewer draws.
  #  - TwoSampleSolverOptions.DefaultScanFindsTheSameRootsAsAFineScan: compares the default
  #    root scan with a test-only fine one over many draws; every TwoSampleProperty test runs
  #    the default scan.
  #  - package.find_package_consumer: installs and compiles a consumer: CMake packaging, which
  #    does not depend on the sanitizer flags.
  #  - WindowPoseEstimator.WithNightShotNoise..., .AQueueWithNoisyOdometry..., .AQueueKeepsItsTrueRange...:
  #    statistics over many windows (a minute each under the sanitizers); the other
  #    WindowPoseEstimator and WindowEstimator tests run the same code on fewer windows.
  skip='^(WindowNoisy\.EmpiricalCovarianceMatchesReportedCovarianceAndTheBound'
  skip+='|TwoSampleSolverOptions\.DefaultScanFindsTheSameRootsAsAFineScan'
  skip+='|package\.find_package_consumer'
  skip+='|WindowPoseEstimator\.WithNightShotNoiseTheWindowErrorIsConsistentWithItsReportedCovariance'
  skip+='|WindowPoseEstimator\.AQueueWithNoisyOdometryIsPublishedWhenTheBeaconsDeclareTheirDisplacementNoise'
  skip+='|WindowPoseEstimator\.AQueueKeepsItsTrueRangeAfterAGlitchDespiteTheNearerMirror)$'
  [ -z "${V2VLP_SANITIZE_ALL:-}" ] || skip='^$'
  # new_delete_type_mismatch=0: Debian's Fast DDS 2.9 deletes some of its own objects through a
  # base of another size (RTPSWriter, StatisticsReaderImpl) whenever a DataWriter or DataReader
  # is deleted -- inside libfastrtps, not ours. The variables reach the child processes of the
  # multi-process tests too.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0 \
  LSAN_OPTIONS="suppressions=$here/scripts/sanitizer-suppressions.txt" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs" --timeout 900 -E "$skip"
  # Every fuzz target for a bounded time from its seed corpus, two at a time (the README's long
  # run is scripts/fuzz.sh with more time). A crash fails the run and keeps its input.
  echo "== fuzzing (libFuzzer, ASan + UBSan) =="
  V2VLP_FUZZ_BUILD="$here/build-asan" "$here/scripts/fuzz.sh" "${V2VLP_FUZZ_SECONDS:-30}"
fi
