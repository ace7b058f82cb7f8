"""``mesocontact measure RUN``: a study point's measurement (mesocontact.study.measure) of one
ring-shear run folder, the bulk engine's or a LAMMPS ring run's, to RUN/measurements.json."""
import argparse
import json
import math
import os

from .. import _files, study


def main(argv=None):
    ap = argparse.ArgumentParser(prog="mesocontact measure",
                                 description="Measure a finished ring-shear run as a study measures each point: the "
                                             "steady window, the band (eq. 2.1) at each height, the surface, the "
                                             "rheology in the band, the contact network and the block errors. RUN: a "
                                             "bulk run folder (mesocontact ringshear) or a LAMMPS ring run's folder "
                                             "(mesocontact export-lammps, after lmp ran it).")
    ap.add_argument("run", help="the run folder")
    ap.add_argument("--out", help="the JSON file to write (default RUN/measurements.json)")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.run):
        raise FileNotFoundError(f"{a.run}: no such run folder")
    setup, m = study.measure_folder(a.run)
    out = a.out or os.path.join(a.run, "measurements.json")
    with _files.written(out) as f:
        json.dump({k: (None if isinstance(v, float) and not math.isfinite(v) else v) for k, v in m.items()}, f,
                  indent=1, sort_keys=True)
    shown = ("steady", "window_start", "window_end", "surface_height", "snapshots_averaged", "blocks")
    print(f"{setup.name}: " + ", ".join(f"{k} = {m[k]:.4g}" if isinstance(m[k], float) else f"{k} = {m[k]}"
                                        for k in shown if k in m) + f"; {len(m)} quantities in {out}")
    if m.get("notes"):
        print(f"  notes: {m['notes']}")
    return 0
