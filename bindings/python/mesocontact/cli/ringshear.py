"""``mesocontact ringshear``: settle a preset's filling, then shear it (mesocontact.bulk.run),
from a config file and ``--set`` keys (mesocontact.config); profile.png from the run."""
import argparse
import os

from .. import bulk, config


def main(argv=None):
    ap = argparse.ArgumentParser(prog="mesocontact ringshear",
                                 description="Split-bottom ring shear: settle a preset's filling, then shear it. "
                                             "Any field can be changed from a config file or --set (--keys lists "
                                             "them with units and ranges). The run folder holds one run: setup.json, "
                                             "config.toml (the resolved configuration, every flag included), "
                                             "snapshots/, vtk/ (snapshots.pvd for ParaView), timeseries.csv, "
                                             "run.log, profile.csv and .png, checkpoint.bin.")
    ap.add_argument("config", nargs="?", help="TOML or JSON config: a preset and the fields it changes (default: the "
                                              "preset alone; with --resume, the run folder's config.toml)")
    ap.add_argument("--preset", choices=bulk.preset_names(), help="the preset to start from (default: the config's, "
                                                             "else demo)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="change a field, e.g. --set law.mu=0.3 --set fill_height=0.03 --set geometry.wedge_angle=30deg "
                         "(dotted for geometry.*, law.*; --keys lists them)")
    ap.add_argument("--out", help="the run folder (default ringshear-<preset>)")
    ap.add_argument("--time", type=float, metavar="SECONDS",
                    help="seconds of shearing, >= 0: the same as --set run_time=SECONDS (default: the config's)")
    ap.add_argument("--threads", type=int, metavar="N",
                    help="threads, >= 0 (0: all cores): the same as --set threads=N (default: the config's, else 0)")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--resume", nargs="?", const="", default=None, metavar="CHECKPOINT",
                   help="continue the folder's run from its checkpoint (default OUT/checkpoint.bin); the same set-up, "
                        "--time may extend it")
    g.add_argument("--overwrite", action="store_true", help="clear a non-empty run folder first (default: refused)")
    ap.add_argument("--no-vtk", action="store_true", help="no VTK files: the same as --set vtk=false")
    ap.add_argument("--quiet", action="store_true", help="no progress line or log on the terminal (run.log still is "
                                                         "written)")
    ap.add_argument("--list", action="store_true", help="print the presets and their reasons")
    ap.add_argument("--keys", action="store_true", help="print every config key with its unit, meaning and valid "
                                                        "range, and stop")
    ap.add_argument("--print-config", action="store_true", help="print the resolved configuration (TOML, units as "
                                                                "comments) and stop")
    a = ap.parse_args(argv)
    if a.list:
        for n in bulk.preset_names():
            print(f"{n}: {bulk.preset(n).why}\n")
        return 0
    if a.keys:
        print(config.describe_keys(), end="")
        return 0
    source = a.config
    if a.resume is not None and source is None and not a.preset and a.out:
        recorded = os.path.join(a.out, "config.toml")
        if os.path.exists(recorded):
            source = recorded  # the folder's own run
    # the flags are --set keys: one validation, and the recorded configuration holds them
    sets = list(a.set) + ([f"preset={a.preset}"] if a.preset else [])
    if a.time is not None:
        sets.append(f"run_time={a.time!r}")
    if a.threads is not None:
        sets.append(f"threads={a.threads}")
    if a.no_vtk:
        sets.append("vtk=false")
    rc = config.resolve(source, sets)
    if a.print_config:
        print(rc.to_toml(units=True), end="")
        return 0
    setup = rc.setup
    out = a.out or f"ringshear-{rc.preset}"
    resume = "" if a.resume is None else (a.resume or os.path.join(out, "checkpoint.bin"))
    if resume and not os.path.exists(resume):
        raise FileNotFoundError(f"--resume: no checkpoint {resume} to continue from")
    record = (f"# the resolved configuration of this run (every flag included); rerun with: mesocontact ringshear "
              f"{os.path.join(out, 'config.toml')} --out NEW_FOLDER\n" + rc.to_toml(units=True))
    s = bulk.run(setup, out, threads=rc.threads, vtk=rc.vtk, resume=resume, quiet=a.quiet, overwrite=a.overwrite,
            records={"config.toml": record})
    import matplotlib.pyplot as plt  # (the backend: cli.main chose a non-interactive one)

    ax = bulk.plot_profile(s["r"], s["omega"], setup.geometry.split_radius, os.path.join(out, "profile.png"),
                      f"{setup.name}: scaled angular velocity, second half of the shearing")
    plt.close(ax.figure)
    print(f"{'stopped' if s['interrupted'] else 'done'}: t = {s['simulated_time']:.4g} s, {s['steps']} steps, "
          f"{s['particle_steps_per_second']:.3g} particle-steps/s; {out}/profile.png, {out}/profile.csv, "
          f"{out}/timeseries.csv, {out}/config.toml, checkpoint {s['checkpoint']}")
    return 130 if s["interrupted"] else 0
