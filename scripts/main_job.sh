#!/usr/bin/env bash
# The main job: set up (install, build), run the default paired study (the
# vibrated bed of studies/vibrated_bed.prm: particle replicas against the
# continuum with four closures) and write its report.
# GRANSCALE_RANKS=K runs the replicas on K MPI ranks.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build_dir=${GRANSCALE_BUILD_DIR:-build}
out=${GRANSCALE_OUTPUT:-output/study_vibrated_bed}
ranks=${GRANSCALE_RANKS:-1}
export GRANSCALE_PYTHON=${GRANSCALE_PYTHON:-$(bash scripts/find_python.sh)}
if [ "$ranks" -gt 1 ]; then
  [ "$(id -u)" = 0 ] && export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  mpirun --oversubscribe -np "$ranks" "$build_dir/granscale" study studies/vibrated_bed.prm --output "$out"
else
  "$build_dir/granscale" study studies/vibrated_bed.prm --output "$out"
fi
echo "report: $out/report.html (index of all reports: $(dirname "$out")/index.html)"
if [ -f output/regime_map_bed/report.html ]; then
  echo "regime map of the bed: output/regime_map_bed/report.html"
else
  echo "regime map of the bed (about 2 minutes): $build_dir/granscale study studies/regime_map_bed.prm"
fi
