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

# Each phase's wall time, printed at the end: where a slow CI run spent its time.
phases=()
phase_start=$SECONDS
phase() {
  phases+=("$(printf '%4d s  %s' $((SECONDS - phase_start)) "$1")")
  phase_start=$SECONDS
}
trap 'echo "== wall time by phase =="; printf "%s\n" "${phases[@]}"; echo "$SECONDS s in all"' EXIT

"$here/scripts/setup.sh" "$here/build"
phase "setup and build (RelWithDebInfo)"
echo "== tests (RelWithDebInfo) =="
ctest --test-dir "$here/build" --output-on-failure -j "$jobs" --timeout 600
phase "tests (RelWithDebInfo)"

if [ -z "${V2VLP_NO_SANITIZE:-}" ]; then
  # Benchmarks are not tests; the sanitizer build skips them.
  # RelWithDebInfo: the sanitizers catch the same faults, and the statistical tests stay fast.
  # The libraries and their tests (real Fast DDS participants and real SUMO among them), without
  # the `v2vlp` executable and the tests that run it as a child process: those add the CLI's glue
  # and DDS discovery between processes, which the plain pass above runs, and cost a good part of
  # this pass's build and test time.
  # clang, with libFuzzer's coverage instrumentation (-fsanitize=fuzzer-no-link): the fuzz targets
  # of fuzz/ are built in this same tree and run after its tests, instead of a third build.
  V2VLP_EXTRA_PACKAGES="clang libclang-rt-14-dev libclang-common-14-dev" CC=clang CXX=clang++ \
  CMAKE_BUILD_TYPE=RelWithDebInfo "$here/scripts/setup.sh" "$here/build-asan" -DV2VLP_SANITIZE=ON -DV2VLP_BUILD_BENCH=OFF \
    -DV2VLP_BUILD_APP=OFF -DV2VLP_BUILD_FUZZ=ON -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link
  phase "setup and build (ASan + UBSan)"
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
  #  - WindowPoseEstimator.TrackedWindowsAndSnapshotsGiveWhatTheFullSearchGivesUnderNoise: the
  #    tracked fit against the full search over many windows (70 s under the sanitizers);
  #    WindowTracking.FastPathAgreesWithTheFullProcedureOverSlidingWindows runs the same paths.
  #  - MisbehaviourDetector.HonestVehicles..., .ADaylightDrive..., .ALedPowerClaimed...,
  #    .AHeadingClaimed...: many drives through the whole pipeline each (45-90 s under the
  #    sanitizers); the detector's light checks run under them in
  #    MisbehaviourDetector.OneCompassGlitch... and in ServiceTest's and FaultTest's spoofed and
  #    faulty streams, its kinematic checks in the short MisbehaviourDetector tests.
  skip='^(WindowNoisy\.EmpiricalCovarianceMatchesReportedCovarianceAndTheBound'
  skip+='|TwoSampleSolverOptions\.DefaultScanFindsTheSameRootsAsAFineScan'
  skip+='|package\.find_package_consumer'
  skip+='|WindowPoseEstimator\.WithNightShotNoiseTheWindowErrorIsConsistentWithItsReportedCovariance'
  skip+='|WindowPoseEstimator\.AQueueWithNoisyOdometryIsPublishedWhenTheBeaconsDeclareTheirDisplacementNoise'
  skip+='|WindowPoseEstimator\.AQueueKeepsItsTrueRangeAfterAGlitchDespiteTheNearerMirror'
  skip+='|WindowPoseEstimator\.TrackedWindowsAndSnapshotsGiveWhatTheFullSearchGivesUnderNoise'
  skip+='|MisbehaviourDetector\.HonestVehiclesAreNeverFlaggedOverFiftyRandomDrives'
  skip+='|MisbehaviourDetector\.ADaylightDriveWeightedWithTheNightBackgroundIsNotFlagged'
  skip+='|MisbehaviourDetector\.ALedPowerClaimedFourTimesTooHighIsFlaggedAndNoPoseOfItIsPublishedAsOk'
  skip+='|MisbehaviourDetector\.AHeadingClaimedThirtyDegreesOffIsFlaggedAndNoPoseOfItIsPublishedAsOk)$'
  [ -z "${V2VLP_SANITIZE_ALL:-}" ] || skip='^$'
  # new_delete_type_mismatch=0: Debian's Fast DDS 2.9 deletes some of its own objects through a
  # base of another size (RTPSWriter, StatisticsReaderImpl) whenever a DataWriter or DataReader
  # is deleted -- inside libfastrtps, not ours. The variables reach the child processes of the
  # multi-process tests too.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0 \
  LSAN_OPTIONS="suppressions=$here/scripts/sanitizer-suppressions.txt" \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$here/build-asan" --output-on-failure -j "$jobs" --timeout 900 -E "$skip"
  phase "tests (ASan + UBSan)"
  # Every fuzz target for a bounded time from its seed corpus, two at a time (the README's long
  # run is scripts/fuzz.sh with more time). A crash fails the run and keeps its input.
  echo "== fuzzing (libFuzzer, ASan + UBSan) =="
  V2VLP_FUZZ_BUILD="$here/build-asan" "$here/scripts/fuzz.sh" "${V2VLP_FUZZ_SECONDS:-30}"
  phase "fuzzing"
fi
