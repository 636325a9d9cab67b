#!/usr/bin/env bash
# The layers of docs/design.md: no folder includes a folder above it, and the
# folders below app/ include no deal.II, but the continuum solvers (continuum/*.cc
# and the headers that only they include).
# Prints every offending include and exits 1; silent and 0 when the house holds.
# Usage: scripts/check_layers.sh [SOURCE_DIR]
set -u
cd "${1:-$(dirname "$0")/..}" || exit 2

# bottom to top
layers=(common particles continuum coupling scenes app)
rank() {
  local i
  for i in "${!layers[@]}"; do
    [[ ${layers[$i]} == "$1" ]] && { echo "$i"; return; }
  done
  echo -1
}

status=0
for folder in "${layers[@]}"; do
  own=$(rank "$folder")
  while IFS= read -r line; do
    file=${line%%:*}
    target=$(sed -n 's/^[^"]*#include "\([^/"]*\)\/.*/\1/p' <<<"${line#*:}")
    [[ -z $target ]] && continue
    other=$(rank "$target")
    if (( other > own )); then
      echo "layers: $file includes $target/ (above $folder/): ${line#*:}"
      status=1
    fi
  done < <(grep -rn --include='*.h' --include='*.cc' '#include "' "$folder")
done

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
