#!/usr/bin/env bash
# The layers of docs/design.md: no folder includes a folder above it, and the
# folders below app/ include no deal.II, but the continuum solvers (continuum/*.cc
# and the headers that only they include).
# Prints every offending include and exits 1; silent and 0 when the house holds.
# Usage: scripts/check_layers.sh [SOURCE_DIR]
set -u
cd "${1:-$(dirname "$0")/..}" || exit 2

# bottom to top; one pass over every include (awk, not a process per line)
layers="common particles continuum coupling scenes app"
status=0
upward=$(grep -rn --include='*.h' --include='*.cc' '#include "' $layers | awk -v layers="$layers" '
  BEGIN { n = split(layers, names, " "); for (i = 1; i <= n; ++i) rank[names[i]] = i }
  {
    colon = index($0, ":"); file = substr($0, 1, colon - 1); rest = substr($0, colon + 1)
    split(file, path, "/"); own = rank[path[1]]
    if (match(rest, /#include "[^\/"]*\//) == 0) next
    target = substr(rest, RSTART + 10, RLENGTH - 11)
    if ((target in rank) && rank[target] > own)
      printf "layers: %s includes %s/ (above %s/): %s\n", file, target, path[1], rest
  }')
if [[ -n $upward ]]; then
  echo "$upward"
  status=1
fi

# deal.II stays in continuum/*.cc and app/
while IFS= read -r line; do
  file=${line%%:*}
  case $file in
    continuum/*.cc) ;;
    continuum/*.h)
      outside=$(grep -rln --include='*.h' --include='*.cc' "#include \"$file\"" common particles coupling scenes app tests benchmarks)
      if [[ -n $outside ]]; then
        echo "layers: $file includes deal.II and is included outside continuum/ (by $(echo $outside)): ${line#*:}"
        status=1
      fi ;;
    *) echo "layers: $file includes deal.II: ${line#*:}"; status=1 ;;
  esac
done < <(grep -rn --include='*.h' --include='*.cc' '#include <deal.II/' common particles continuum coupling scenes)

exit $status
