"""`coarse_grain`: the fields of a source over a window of snapshots, averaged, resolved or smoothed
in time."""
import numpy as np

from .._core import cg as _cg
from ..progress import Progress
from .fields import _dataset, setup_of, derive, options, snapshots_in, snapshots_of, sums
from .steady import steady_window


def coarse_grain(source, opts=None, *, time="average", window=None, time_width=None, quiet=False, setup=None, **kw):
    """Continuum fields of a run, a snapshot or a live simulation, as an xarray Dataset.

    Parameters
    ----------
    source : path, snapshot dict, bulk.Simulation, or a list of them
        A run folder (its snapshots/*.bin and setup.json), snapshot files, read_snapshot() dicts,
        or a live Simulation (its current state).
    opts : Options, optional
        Built by `options` from ``setup`` (default: the run folder's setup.json) and ``**kw``
        (``kernel``, ``width``, ``r``, ``z``, ...) when not given.
    time : {"average", "resolved", "smoothed"}
        Average the sums over the snapshots in ``window``; keep one field per snapshot; or
        average with a Gaussian of standard deviation ``time_width`` [s] about each snapshot.
    window : (t0, t1) or "steady", optional
        Snapshot times [s] to use (default all). "steady": the window `steady_window` finds.
    quiet : bool
        No progress bar.

    Returns
    -------
    xarray.Dataset
        Fields on the grid (dims ``r, z`` or ``z`` or ``x, y, z``; ``i, j`` tensor components;
        ``time`` unless averaged), each with ``units``; ``attrs["times"]`` the snapshot times used.
    """
    if time not in ("average", "resolved", "smoothed"):
        raise ValueError(f"time must be 'average', 'resolved' or 'smoothed', got {time!r}")
    if opts is None:
        opts = options(setup if setup is not None else setup_of(source), **kw)
    elif kw:
        raise ValueError(f"pass either opts or keyword options, not both ({sorted(kw)})")
    core = opts.core()
    items = snapshots_of(source)
    if window == "steady":
        window = steady_window(items, opts, quiet=quiet).window
    if window is not None:
        items = snapshots_in(items, window)
    prog = Progress(len(items), "coarse-graining", quiet)
    times, per = [], []
    for it in items:
        t, s = sums(it, core)
        prog.step()
        times.append(t)
        per.append(s)
    attrs = {"times": np.asarray(times), "snapshots": len(times)}
    if time == "average":
        total = _cg.Sums(per[0].points)
        for s in per:
            total.add(s)
        return _dataset(derive(total, core), opts, attrs=attrs)
    if time == "resolved":
        fs = [derive(s, core) for s in per]
    else:
        if not (time_width and time_width > 0):
            raise ValueError(f"time='smoothed' needs time_width > 0 [s], got {time_width}")
        tt = np.asarray(times)
        fs = []
        for t in tt:
            w = np.exp(-0.5 * ((tt - t) / time_width) ** 2)
            total = _cg.Sums(per[0].points)
            for wk, s in zip(w, per):
                if wk > 1e-12:
                    total.add(s, float(wk))
            fs.append(derive(total, core))
    stacked = {k: np.stack([f[k] for f in fs]) for k in fs[0]}
    return _dataset(stacked, opts, times=times, attrs=attrs)
