"""Writing coarse-grained fields: CSV (the scalar columns) and legacy VTK."""
import numpy as np

from .. import _files


def _scalar_columns(ds):
    cols = {}
    for k, v in ds.data_vars.items():
        a = np.asarray(v.values)
        grid_dims = [d for d in v.dims if d not in ("i", "j", "k")]
        if len(grid_dims) != len(v.dims):
            comps = [d for d in v.dims if d in ("i", "j", "k")]
            labels = [ds[d].values for d in comps]
            for idx in np.ndindex(*[len(lab) for lab in labels]):
                cols[k + "_" + "".join(str(labels[m][i]) for m, i in enumerate(idx))] = a[(...,) + idx]
        else:
            cols[k] = a
    return cols


def write_csv(ds, path):
    """Every field of a time-averaged Dataset as one CSV row per grid point (tensors by component)."""
    names = [d for d in ("x", "y", "r", "z") if d in ds.dims]
    grids = np.meshgrid(*[ds[d].values for d in names], indexing="ij")
    cols = _scalar_columns(ds)
    header = names + list(cols)
    data = np.column_stack([g.ravel() for g in grids] + [np.asarray(c).ravel() for c in cols.values()])
    with _files.written(path, "w") as f:
        np.savetxt(f, data, delimiter=",", header=",".join(header), comments="", fmt="%.9g")
    return path


def write_vtk(ds, path):
    """A time-averaged Dataset as a VTK structured grid (legacy ASCII .vtk) for ParaView: in (r, z)
    the points lie in the x-z plane at phi = 0; scalars, vectors and tensors as point data."""
    names = [d for d in ("x", "y", "r", "z") if d in ds.dims]
    axes = [ds[d].values for d in names]
    shape = [len(a) for a in axes]
    g = np.meshgrid(*axes, indexing="ij")
    pts = np.zeros((int(np.prod(shape)), 3))
    if names == ["r", "z"]:
        pts[:, 0], pts[:, 2] = g[0].ravel(order="F"), g[1].ravel(order="F")
        dims = (shape[0], 1, shape[1])
    elif names == ["z"]:
        pts[:, 2] = g[0].ravel(order="F")
        dims = (1, 1, shape[0])
    else:
        for k in range(3):
            pts[:, k] = g[k].ravel(order="F")
        dims = tuple(shape)
    with _files.written(path, "w") as f:
        f.write("# vtk DataFile Version 3.0\nmesocontact coarse-grained fields\nASCII\nDATASET STRUCTURED_GRID\n")
        f.write(f"DIMENSIONS {dims[0]} {dims[1]} {dims[2]}\nPOINTS {len(pts)} double\n")
        np.savetxt(f, pts, fmt="%.9g")
        f.write(f"POINT_DATA {len(pts)}\n")
        for k, v in ds.data_vars.items():
            a = np.asarray(v.values, float)
            extra = a.shape[len(names):]
            flat = a.reshape(tuple(shape) + extra)
            flat = np.moveaxis(flat, range(len(names)), range(len(names))[::-1]).reshape((len(pts),) + extra)
            if extra == ():
                f.write(f"SCALARS {k} double 1\nLOOKUP_TABLE default\n")
                np.savetxt(f, flat, fmt="%.9g")
            elif extra == (3,) and not k.endswith("eigenvalues"):
                f.write(f"VECTORS {k} double\n")
                np.savetxt(f, flat, fmt="%.9g")
            elif extra == (3, 3):
                f.write(f"TENSORS {k} double\n")
                np.savetxt(f, flat.reshape(len(pts), 9), fmt="%.9g")
            else:
                f.write(f"SCALARS {k} double {extra[0]}\nLOOKUP_TABLE default\n")
                np.savetxt(f, flat, fmt="%.9g")
    return path
