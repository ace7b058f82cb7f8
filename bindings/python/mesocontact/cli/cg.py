"""``mesocontact cg RUN``: a ring-shear run's continuum fields (mesocontact.cg): CSV, VTK,
netCDF, the band's fit and fields.png."""
import argparse
import os

from .. import _files, cg


def main(argv=None):
    """mesocontact cg RUN_DIR [--kernel gauss] [--width 1d] ...: fields, band fit, CSV, VTK, plots."""
    ap = argparse.ArgumentParser(prog="mesocontact cg", description="Coarse-grain a ring-shear run into continuum "
                                 "fields, (r, z) or z: CSV, VTK structured grid, netCDF, plots, the band's fit.")
    ap.add_argument("run", help="a run folder (snapshots/*.bin, setup.json), snapshot files, or a LAMMPS ring run's "
                                "folder (mesocontact export-lammps, after lmp ran it: dump.atoms, dump.contacts)",
                    nargs="+")
    ap.add_argument("--kernel", default="gauss", choices=("gauss", "lucy", "heaviside"),
                    help="coarse-graining function (default gauss)")
    ap.add_argument("--width", default="1d", help="kernel width [m] or a multiple of <d> like 2d (default 1d)")
    ap.add_argument("--spacing", default=None, help="grid spacing [m] or like 0.5d (default width/2; heaviside: the "
                                                    "width)")
    ap.add_argument("--coordinates", default="rz", choices=("rz", "z"),
                    help="rz: averaged over the azimuth; z: over the wedge's floor too (default rz)")
    ap.add_argument("--window", default="steady", help="'steady' (chosen from the data), 'all', or T0,T1 [s] "
                                                       "(default steady)")
    ap.add_argument("--setup", default=None, help="setup.json (default: the run folder's)")
    ap.add_argument("--out", default=None, help="output folder (default RUN/cg)")
    ap.add_argument("--netcdf", action="store_true", help="also write fields.nc")
    ap.add_argument("--method", default="automatic", choices=("automatic", "direct", "mesh"),
                    help="Gaussian sums: mesh (lattice and convolution, the automatic choice in rz) or direct "
                         "(default automatic)")
    ap.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    a = ap.parse_args(argv)
    src = a.run if len(a.run) > 1 else a.run[0]
    for p in a.run:
        if not os.path.exists(p):
            raise FileNotFoundError(f"{p}: no such run folder or snapshot file (a run folder holds snapshots/*.bin and "
                                    "setup.json, as mesocontact ringshear writes it)")
    # FileNotFoundError (exit 2) before anything else; a LAMMPS ring run's dumps are read here, once
    items = cg.snapshots_of(src)
    setup = a.setup or cg.setup_of(src)
    if setup is None:
        ap.error("no setup.json found next to the snapshots: pass --setup")
    window = None
    if a.window not in ("steady", "all"):
        try:
            window = tuple(float(v) for v in a.window.split(","))
        except ValueError:
            window = ()
        if len(window) != 2 or not window[0] <= window[1]:
            ap.error(f"--window must be 'steady', 'all' or T0,T1 with T0 <= T1 [s], got {a.window!r}")
        cg.snapshots_in(items, window)  # refused from the headers, before anything is written
    opts = cg.options(setup, coordinates=a.coordinates, kernel=a.kernel, width=a.width, spacing=a.spacing, method=a.method)
    out = a.out or os.path.join(a.run[0] if os.path.isdir(a.run[0]) else os.path.dirname(a.run[0]), "cg")
    os.makedirs(out, exist_ok=True)
    if a.window == "steady":
        if a.coordinates != "rz":  # the band is found in (r, z)
            sw = cg.steady_window(items, cg.options(setup, coordinates="rz", width=a.width))
        else:
            sw = cg.steady_window(items, opts)
        window = sw.window
        if not a.quiet:
            print(f"steady window {window[0]:.4g}-{window[1]:.4g} s ({'band stopped moving' if sw.steady else 'NOT steady: the band still moves'})")
    ds = cg.coarse_grain(items, opts, window=window, quiet=a.quiet)
    cg.write_csv(ds, os.path.join(out, "fields.csv"))
    cg.write_vtk(ds, os.path.join(out, "fields.vtk"))
    if a.netcdf:
        with _files.written_path(os.path.join(out, "fields.nc")) as tmp:
            ds.to_netcdf(tmp)
    if a.coordinates == "rz":
        import matplotlib.pyplot as plt  # (the backend: cli.main chose a non-interactive one)

        band = cg.fit_band(ds)
        band.to_csv(os.path.join(out, "band.csv"))
        fig, axs = plt.subplots(2, 3, figsize=(15, 7))
        panels = [("omega", "scaled angular velocity"), ("volume_fraction", "volume fraction"),
                  ("pressure", "pressure"), ("friction", "friction tau/p"), ("shear_rate", "shear rate"),
                  ("fabric_deviatoric", "structural anisotropy F_dev")]
        for ax, (nm, what) in zip(axs.ravel(), panels):
            cg.plot_field(ds, nm, ax=ax, band=band)
            ax.set_title(what, fontsize=9)
        fig.tight_layout()
        _files.save_figure(fig, os.path.join(out, "fields.png"), dpi=100)
        plt.close(fig)
        if not a.quiet:
            print(band)
    if not a.quiet:
        print(f"{len(ds.attrs['times'])} snapshots; {out}/fields.csv, fields.vtk" + (", band.csv, fields.png" if a.coordinates == "rz" else ""))
    return 0
