"""Opens a run's snapshot XDMF files with an independent reader (meshio) and checks them against the
snapshots' HDF5 files read with h5py: every snapshot_NNNNNN.xdmf (points, the polyvertex cells,
velocity, id, diameter), and the series snapshots.xdmf (one step per snapshot, in order, at the
snapshots' times).  Usage: check_xdmf.py DIR EXPECTED_SNAPSHOTS.  Exit code 0 when all holds."""
import glob
import os
import sys

import h5py
import meshio
import numpy as np

directory, expected = sys.argv[1], int(sys.argv[2])
snapshots = sorted(glob.glob(os.path.join(directory, "snapshot_*.h5")))
assert len(snapshots) == expected, f"{len(snapshots)} snapshots, expected {expected}"
times = []
for h5_path in snapshots:
    with h5py.File(h5_path, "r") as f:
        x, v, d = f["/positions"][()], f["/velocities"][()], f.attrs["diameter"]
        times.append(float(f.attrs["time"]))
    m = meshio.read(h5_path[:-3] + ".xdmf")
    n = x.shape[0]
    assert m.points.shape == x.shape and np.array_equal(m.points, x), h5_path
    assert len(m.cells) == 1 and m.cells[0].type == "vertex" and m.cells[0].data.shape == (n, 1), h5_path
    assert np.array_equal(m.cells[0].data[:, 0], np.arange(n)), h5_path
    assert np.array_equal(m.point_data["velocity"], v), h5_path
    assert np.array_equal(m.point_data["id"][:, 0], np.arange(n)), h5_path
    assert np.all(m.point_data["diameter"] == d), h5_path
with meshio.xdmf.TimeSeriesReader(os.path.join(directory, "snapshots.xdmf")) as series:
    points, cells = series.read_points_cells()
    assert series.num_steps == expected, f"series of {series.num_steps} steps, expected {expected}"
    for k, h5_path in enumerate(snapshots):
        t, point_data, _ = series.read_data(k)
        assert t == times[k], f"step {k} at t = {t}, its snapshot at {times[k]}"
        with h5py.File(h5_path, "r") as f:
            assert np.array_equal(point_data["velocity"], f["/velocities"][()]), h5_path
print(f"xdmf: {expected} snapshots and their series read by meshio {meshio.__version__}, values equal")
