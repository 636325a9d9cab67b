#!/usr/bin/env bash
# The command line under AddressSanitizer and UndefinedBehaviorSanitizer on the bad-input table and
# the runs that stop, restart and recover: granscale and the command-line tests built with
# GRANSCALE_SANITIZE=ON in a build directory of their own, then those tests run against the
# sanitized binary; any report of either sanitizer makes its test fail (a child's report is on the
# stderr the tests read, and its exit code is not the one they expect). Leaks are not checked here:
# MPI and deal.II keep their own allocations to the end of the process.
# Not in CI: every deal.II translation unit of app/ and continuum/ is built instrumented (533 s at -j2
# here with ccache half warm), then the tests take 156 s. The deal.II-free tests: scripts/sanitize.sh.
# Left out: CliTest.DiluteGasPlacementFitsInMemory limits the address space (ulimit -v), in which
# AddressSanitizer cannot map its shadow memory.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${GRANSCALE_SANITIZE_CLI_DIR:-build-sanitize-cli}
mkdir -p "$dir"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DGRANSCALE_SANITIZE=ON -DGRANSCALE_BUILD_BENCHMARKS=OFF \
  > "$dir/configure.log"
cmake --build "$dir" -j "${GRANSCALE_BUILD_JOBS:-2}" --target granscale test_cli
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export GRANSCALE_STRICT_UNITS=1
tests=(MalformedInputGivesOneLineAndExitCodeTwo WalledScenesRunAndCheckTheirInput UsageErrorsExitWithTwo
  CheckReadsEveryShippedFileWithoutRunningIt TwoRunsCannotShareAnOutputDirectory
  RestartFromCheckpointMatchesUninterruptedRun RestartWithTheTcModelMatchesUninterruptedRun
  KillNineLeavesAWholeCheckpointAndItContinuesExactly SigtermEndsTheRunWithItsOutputsAndItContinuesExactly
  AnInelasticCollapseOrASignalInsideAWindowEndsTheRun TheWorkWatchdogStopsARunWhoseRateOutgrowsItsEstimate
  ContinuumScenesRunAndCheckTheirInput HomogeneousStatistics EveryCommandHasItsOwnHelp ParamsListsEveryDeclaredEntry)
filter=$(printf 'CliTest.%s:' "${tests[@]}")
"$dir/tests/test_cli" --gtest_brief=1 --gtest_filter="${filter%:}"
echo "sanitized command line: ${#tests[@]} tests clean"
