#!/usr/bin/env bash
# The continuum solvers' failures reach the user in a Debug build too: granscale built with
# CMAKE_BUILD_TYPE=Debug (deal.II's debug library, its assertions on, which once aborted a KINSOL
# failure inside a continuation with no message) runs the shipped 0D and 1D scenes, which must
# converge (exit 0, summary.json), and beds that cannot, which must say why in one line (exit 1),
# and a transient that runs out of its budget, which must say so in summary.json (exit 0).  Never an
# abort or a signal.  Not part of the test command: a second full deal.II build (about 10 minutes
# at -j2 with a cold ccache) and slow -O0 solves.
#
#   bash scripts/debug_check.sh        (GRANSCALE_DEBUG_BUILD_DIR: the build directory, default build-debug)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${GRANSCALE_DEBUG_BUILD_DIR:-build-debug}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug -DGRANSCALE_BUILD_TESTS=OFF -DGRANSCALE_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$build" --target granscale -j "${GRANSCALE_JOBS:-2}" > /dev/null
bin="$build/granscale"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

# check NAME PRM EXPECTED_EXIT TEXT: the run's exit code, and TEXT in its last stderr line (exit 1) or
# in its summary.json (exit 0; empty TEXT: the summary only)
check() {
  local name=$1 prm=$2 expected=$3 text=$4 rc=0
  timeout 1200 "$bin" run "$prm" --output "$work/$name" > "$work/$name.out" 2> "$work/$name.err" || rc=$?
  local last
  last=$(tail -n 1 "$work/$name.err")
  local verdict=ok
  if [ "$rc" != "$expected" ]; then
    verdict="exit $rc, expected $expected"
  elif grep -q "An error occurred in line" "$work/$name.err"; then
    verdict="a deal.II assertion's dump on stderr"
  elif [ "$rc" = 1 ] && ! grep -qF -- "$text" <<< "$last"; then
    verdict="no '$text' in its message"
  elif [ "$rc" = 0 ] && { [ ! -s "$work/$name/summary.json" ] || ! grep -qF -- "$text" "$work/$name/summary.json"; }; then
    verdict="no summary.json with '$text'"
  fi
  if [ "$verdict" = ok ]; then
    echo "debug check: $name ok (exit $rc) ${last:0:160}"
  else
    echo "debug check: $name FAILED: $verdict; stderr ends: ${last:0:300}"
    failures=$((failures + 1))
  fi
}

for prm in continuum/prm/homogeneous_0d.prm continuum/prm/inclined_channel_1d.prm continuum/prm/vibrated_bed_1d.prm \
           continuum/prm/vibrated_bed_1d_open.prm; do
  check "$(basename "$prm" .prm)" "$prm" 0 '"provenance"'
done
# a dense, strongly inelastic bed (r = 0.5, 40 per unit width): no steady state is reached
sed -e '0,/set Restitution = 0.9/s//set Restitution = 0.5/' -e 's/Mass per width = 8/Mass per width = 40/' \
  continuum/prm/vibrated_bed_1d.prm > "$work/dense_bed.prm"
check dense_bed "$work/dense_bed.prm" 1 "did not converge"
# a floor too weak to hold the bed (A = 0.001)
sed -e 's/set Amplitude = 0.1/set Amplitude = 0.001/' continuum/prm/vibrated_bed_1d.prm > "$work/weak_floor.prm"
check weak_floor "$work/weak_floor.prm" 1 "did not converge"
# the transient cross-check stopped by its work budget
{ cat continuum/prm/vibrated_bed_1d.prm
  printf 'subsection Transient\n  set Run = true\n  set Maximum residual evaluations = 1000\nend\n'; } > "$work/budget.prm"
check transient_budget "$work/budget.prm" 0 "used up its budget"
# a steep channel (40 degrees) with its transient
{ sed -e 's/Inclination = 20/Inclination = 40/' continuum/prm/inclined_channel_1d.prm
  printf 'subsection Transient\n  set Run = true\nend\n'; } > "$work/steep_channel.prm"
check steep_channel "$work/steep_channel.prm" 0 '"transient_message"'

if [ "$failures" -gt 0 ]; then
  echo "debug check: $failures case(s) failed"
  exit 1
fi
echo "debug check: all cases reached the user"
