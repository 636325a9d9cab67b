"""Reads a run's grid-field XDMF (DIR/output_fields.xdmf) as a viewer would, with the XML parser and
h5py alone (meshio, Debian's independent XDMF reader, has no structured meshes), and checks it
against DIR/output.h5: one uniform co-rectilinear grid per width; its node dimensions one more than
the cells of every field; its origin and spacing, slowest axis first, the box's lower corner and its
extent over the cells; every attribute cell-centred, of the type its rank says, naming a dataset that
exists with exactly the declared dimensions; every dataset of the width's group but `cells` shown;
and the density integrated over the cells with the XDMF's own spacing equal to the particles' mass.
Usage: check_grid_xdmf.py DIR MASS.  Exit code 0 when all holds."""
import os
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

directory, mass = sys.argv[1], float(sys.argv[2])
root = ET.parse(os.path.join(directory, "output_fields.xdmf")).getroot()
collection = root.find("Domain/Grid")
assert collection.get("GridType") == "Collection" and collection.get("CollectionType") == "Spatial"
grids = collection.findall("Grid")
with h5py.File(os.path.join(directory, "output.h5"), "r") as f:
    lower, extent = f["/fields/lower"][()], f["/fields/extent"][()]
    dim = len(lower)
    widths = f["/fields/widths"][()]
    assert len(grids) == len(widths), f"{len(grids)} grids for {len(widths)} widths"
    for iw, grid in enumerate(grids):
        group = f"/fields/w{iw}"
        shape = f[group + "/density"].shape
        assert len(shape) == dim, f"{group}/density has shape {shape}"
        cells = f[group + "/cells"][()]
        assert tuple(int(c) for c in cells[::-1]) == shape, f"{group}: cells {cells}, density {shape}"
        topology = grid.find("Topology")
        assert topology.get("TopologyType") == f"{dim}DCoRectMesh"
        assert [int(d) for d in topology.get("Dimensions").split()] == [s + 1 for s in shape]
        origin, spacing = [np.array([float(v) for v in item.text.split()]) for item in grid.find("Geometry")]
        assert np.allclose(origin, lower[::-1], rtol=0, atol=1e-12), (origin, lower)
        assert np.allclose(spacing, (extent / cells)[::-1], rtol=1e-14), (spacing, extent, cells)
        shown = set()
        for attribute in grid.findall("Attribute"):
            assert attribute.get("Center") == "Cell"
            item = attribute.find("DataItem")
            name, path = item.text.strip().split(":")
            assert name == "output.h5" and path.startswith(group + "/"), item.text
            dims = tuple(int(d) for d in item.get("Dimensions").split())
            assert f[path].shape == dims, f"{path}: {f[path].shape} against declared {dims}"
            rank = len(dims) - dim
            expected = ["Scalar", "Vector", "Tensor" if dim == 3 else "Matrix"][rank]
            assert attribute.get("AttributeType") == expected, (path, attribute.get("AttributeType"))
            assert attribute.get("Name") == path.split("/")[-1]
            shown.add(path.split("/")[-1])
        stored = set(f[group].keys()) - {"cells"}
        assert shown == stored, f"{group}: not shown {stored - shown}, unknown {shown - stored}"
        integral = f[group + "/density"][()].sum() * np.prod(spacing)
        assert abs(integral - mass) <= 1e-9 * mass, f"{group}: mass {integral} against {mass}"
print(f"grid xdmf: {len(grids)} widths, shapes, geometry and mass ({mass:g}) consistent with output.h5")
