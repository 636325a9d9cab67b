#!/usr/bin/env bash
# Install what is missing (Debian 12 packages) and build granscale (Release)
# into ./build.  Safe to run again: installs nothing that is there already and
# rebuilds only what changed.
#   GRANSCALE_BUILD_DIR   build directory (default: build)
#   GRANSCALE_JOBS        parallel build jobs (default: number of cores)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake libdeal.ii-dev petsc-dev libsundials-dev libeigen3-dev libhdf5-dev
          libgtest-dev libbenchmark-dev python3-numpy python3-h5py python3-matplotlib python3-meshio ccache)
# what only the tests need (scripts/test.sh: chromium, to render the reports)
packages+=(${GRANSCALE_TEST_PACKAGES:-})
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "granscale setup: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

build_dir=${GRANSCALE_BUILD_DIR:-build}
jobs=${GRANSCALE_JOBS:-$(nproc)}
mkdir -p "$build_dir"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release > "$build_dir/cmake.log" 2>&1 || { cat "$build_dir/cmake.log"; exit 1; }
cmake --build "$build_dir" -j "$jobs"
