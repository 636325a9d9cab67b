#!/usr/bin/env bash
# Set up (install, build) and run the whole test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build_dir=${GRANSCALE_BUILD_DIR:-build}
ctest --test-dir "$build_dir" --output-on-failure -j "${GRANSCALE_TEST_JOBS:-2}"
