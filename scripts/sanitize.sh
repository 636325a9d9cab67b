#!/usr/bin/env bash
# The tests that need no deal.II (the engine, the coarse-graining and pairing, the wall laws, the
# scenes, the shared pieces) built with AddressSanitizer and UndefinedBehaviorSanitizer in a build
# directory of their own and run: any report of either (leaks included) stops the script with a
# non-zero exit code. Only these targets are built, so no deal.II translation unit is compiled.
# Each test program runs in two shards at once; the ten-million-collision run of the driven gas is
# left out (its code is the shorter driven tests'; sanitized it takes a minute).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${GRANSCALE_SANITIZE_DIR:-build-sanitize}
targets=(test_common test_particles test_coupling test_coupling_engine test_wall_laws test_scenes)
mkdir -p "$dir"
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=Release -DGRANSCALE_SANITIZE=ON -DGRANSCALE_BUILD_BENCHMARKS=OFF \
  > "$dir/configure.log"
cmake --build "$dir" -j "${GRANSCALE_BUILD_JOBS:-2}" --target "${targets[@]}"
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export GRANSCALE_STRICT_UNITS=1 # every dataset written has its units (common/units.h)
for t in "${targets[@]}"; do
  for shard in 0 1; do
    GTEST_TOTAL_SHARDS=2 GTEST_SHARD_INDEX=$shard "$dir/tests/$t" --gtest_brief=1 \
      --gtest_filter=-InelasticCollapse.SeedDrivenGasRunsTenMillionCollisions > "$dir/$t.$shard.log" 2>&1 &
  done
  status=0
  wait -n || status=$?
  wait -n || status=$?
  if [ "$status" -ne 0 ]; then
    cat "$dir/$t.0.log" "$dir/$t.1.log"
    echo "sanitized: $t FAILED (logs above)" >&2
    exit 1
  fi
  echo "sanitized: $t clean ($(grep -h "tests from" "$dir/$t.0.log" "$dir/$t.1.log" | tr '\n' ' '))"
done
echo "sanitized tests: all clean"
