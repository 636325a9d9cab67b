#!/usr/bin/env bash
# Set up (install, build) and run the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
GRANSCALE_TEST_PACKAGES="chromium" bash scripts/setup.sh
build_dir=${GRANSCALE_BUILD_DIR:-build}
ctest --test-dir "$build_dir" --output-on-failure -j "${GRANSCALE_TEST_JOBS:-2}"
# then the deal.II-free tests under AddressSanitizer and UndefinedBehaviorSanitizer (about 2 minutes
# of tests after a 3-minute build; GRANSCALE_SANITIZE_TESTS=0 skips them)
if [ "${GRANSCALE_SANITIZE_TESTS:-1}" != 0 ]; then
  bash scripts/sanitize.sh
fi
