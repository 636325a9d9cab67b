#!/usr/bin/env bash
# Print a Python interpreter that has numpy, h5py and matplotlib: Debian's
# /usr/bin/python3 first (a python3 earlier on PATH may be a separate build).
for p in /usr/bin/python3 python3; do
  if command -v "$p" > /dev/null 2>&1 && "$p" -c "import numpy, h5py, matplotlib" > /dev/null 2>&1; then
    command -v "$p"
    exit 0
  fi
done
echo "granscale: no python3 with numpy, h5py and matplotlib (apt-get install python3-numpy python3-h5py python3-matplotlib)" >&2
exit 1
