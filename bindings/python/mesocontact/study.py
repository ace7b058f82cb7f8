"""Studies: ring-shear runs over swept parameters, each point coarse-grained in its steady state.

    mesocontact study studies/ch4-friction.toml        # runs, resumes, writes table.csv and the plots

A study file holds a base set-up (a ring-shear config, see mesocontact.config) and the swept keys::

    [study]
    name = "ch4-friction"
    why = "..."                   # the reasons for the numbers, written beside the results
    analysis = "friction"         # the plots and fits: filling_height, friction, cohesion, rheology,
                                  # attribution (one choice at a time against a base point)
    # label = ["law.mu"]          # the swept keys that name a point in the plots (default: all)
    output = "results/ch4"        # folder (relative to the study file; default: its name beside it)
    [base]                        # a ring-shear config: preset and changed fields
    preset = "demo"
    run_time = 4.0
    [sweep]                       # equal-length lists, taken together point by point ("zip")
    "law.mu" = [0.0, 0.1, 0.3, 1.0]
    # grid = true                 # or every combination of the lists

Each point runs in ``points/NN/`` (a ring-shear run folder with its config.toml). A point is done
when its recorded config.toml resolves to the study's configuration of that point and its
``measured.json`` exists; a killed study resumes a point from its checkpoint and skips the points
done. A point folder that ran another configuration (the study file changed since) is never
reused: the study is refused, naming each changed key with both values, unless ``--force``
clears and reruns it; one whose only change is a longer run_time continues from its end-of-run
checkpoint with ``--extend`` (to the bits of the longer run). Measured per point (`measure`): the steady window, the band at the surface and
in the bulk (eq. 2.1-2.3, 5.5), the band-averaged rheology (mu, p*, I, nu, F_v, F_dev, eq. 6.4-6.20),
the contact network (strong share, force PDF tail eq. 5.8, <f> against eq. 5.7) and the global
Bond number (5.3); the cells inside the band go to ``points/NN/local.csv`` for the local rheology.
The average runs over the steady window (`mesocontact.cg.steady_window`: the band no longer
drifts), and never over the first half of the shearing.
"""
import csv
import itertools
import json
import math
import os
import shutil
import sys
import time

import numpy as np

from . import _files
from .io import between_mobile

from . import bulk, cg
from ._core import Pair, law_names
from . import config as _config
from .cg import centre_profile, fit_centre_profile  # noqa: F401  (the band centre's closed form, here too)
from .study_analysis import FITS, analyse, attribution_causes, read_table  # noqa: F401  (read_table: here too)
from .verdicts import standard_error

ANALYSES = tuple(FITS)  # the analyses study_analysis defines, by name


class Study:
    """A study file, resolved: ``name``, ``why``, ``analysis``, ``output`` folder, ``points``
    (one `mesocontact.config.RunConfig` each) and ``swept`` (the values of the swept keys per point)."""

    def __init__(self, path_or_dict, output=None):
        if isinstance(path_or_dict, dict):
            cfg, here, self.source = path_or_dict, os.getcwd(), None
        else:
            cfg, here = _config.load(path_or_dict), os.path.dirname(os.path.abspath(path_or_dict))
            self.source = os.path.relpath(os.path.abspath(path_or_dict))
        bad = set(cfg) - {"study", "base", "sweep"}
        if bad:
            raise ValueError(f"unknown study section(s) {sorted(bad)}; expected study, base, sweep")
        st = dict(cfg.get("study", {}))
        bad = set(st) - {"name", "why", "analysis", "output", "threads", "label"}
        if bad:
            raise ValueError(f"unknown [study] key(s) {sorted(bad)}; expected name, why, analysis, output, threads, label")
        self.name = str(st.get("name", "study"))
        self.why = str(st.get("why", ""))
        self.analysis = st.get("analysis", "rheology")
        if self.analysis not in ANALYSES:
            raise ValueError(f"[study] analysis must be one of {', '.join(ANALYSES)}, got {self.analysis!r}")
        out = output or st.get("output", self.name)
        self.output = os.path.normpath(out if os.path.isabs(out) else os.path.join(here, out))
        self.threads = int(st.get("threads", 1))
        base = cfg.get("base", {})
        if not isinstance(base, dict):
            raise ValueError("[base] must be a table (a ring-shear config)")
        sweep = dict(cfg.get("sweep", {}))
        grid = sweep.pop("grid", False)
        if not isinstance(grid, bool):
            raise ValueError(f"[sweep] grid must be true or false, got {grid!r}")
        if not sweep:
            raise ValueError("[sweep] needs at least one swept key, e.g. \"law.mu\" = [0.0, 0.3]")
        for k, v in sweep.items():
            if not isinstance(v, list) or not v:
                raise ValueError(f"[sweep] {k} must be a non-empty list of values, got {v!r}")
        keys = list(sweep)
        if grid:
            combos = list(itertools.product(*(sweep[k] for k in keys)))
        else:
            n = {len(v) for v in sweep.values()}
            if len(n) != 1:
                raise ValueError(f"[sweep] lists must have equal lengths (taken together), got "
                                 f"{ {k: len(v) for k, v in sweep.items()} }; or set grid = true")
            combos = list(zip(*(sweep[k] for k in keys)))
        self.keys = keys
        self.label = st.get("label", [])
        if not isinstance(self.label, list) or not set(self.label) <= set(keys):
            raise ValueError(f"[study] label must be a list of swept keys ({', '.join(keys)}), got {self.label!r}")
        self.swept = [dict(zip(keys, c)) for c in combos]
        self.points = []
        for i, values in enumerate(self.swept):
            sets = [f"{k}={_config._toml_value(v)}" for k, v in values.items()]
            try:
                rc = _config.resolve(base, sets)
            except ValueError as e:
                raise ValueError(f"study point {i} ({', '.join(sets)}): {e}") from None
            rc.threads = self.threads if "threads" not in base else rc.threads
            rc.vtk = False if "vtk" not in base else rc.vtk
            rc.setup.name = f"{self.name}[{i}]"
            self.points.append(rc)

    def point_dir(self, i):
        return os.path.join(self.output, "points", f"{i:02d}")

    def state(self, i):
        """(state, differences) of point i's folder: "new" (nothing ran there), "started" (its run
        began: resumable or restarted), "failed" (its run blew up: ``failed.txt``), "done"
        (measured), "shorter" (it ran this configuration with a shorter run_time, and its
        checkpoint at the end of that run is kept: `run_study` with ``extend`` continues it) or
        "stale" (its recorded config.toml is not this study's point i); "shorter" and "stale" list
        in ``differences`` (key, value it ran with, value the study now gives)."""
        d = self.point_dir(i)
        cfg = os.path.join(d, "config.toml")
        if not os.path.exists(cfg):
            return "new", []
        try:
            ran = _config.resolve(cfg)
        except ValueError as e:
            return "stale", [("config.toml", f"unreadable ({e})", "this study's point")]
        diffs = ran.differences(self.points[i])
        if diffs and _only_longer(diffs) and _continuable(d):
            return "shorter", diffs
        if diffs:
            return "stale", diffs
        if os.path.exists(os.path.join(d, "measured.json")):
            return "done", []
        if os.path.exists(os.path.join(d, "failed.txt")):
            return "failed", []
        return "started", []

    def done(self, i):
        """Whether point i ran with exactly this study's configuration and was measured."""
        return self.state(i)[0] == "done"

    def __repr__(self):
        return f"Study({self.name!r}, {len(self.points)} points over {', '.join(self.keys)}, analysis={self.analysis!r})"


def _only_longer(diffs):
    """Whether the only change is a longer run_time (a run continued from its end computes what the
    longer run computes: the steps never depend on when the run ends)."""
    return len(diffs) == 1 and diffs[0][0] == "run_time" and None not in diffs[0][1:] and diffs[0][2] > diffs[0][1]


def _continuable(d):
    return os.path.exists(os.path.join(d, "checkpoint.bin")) and os.path.isdir(os.path.join(d, "snapshots"))


def _stale_message(study, stale, shorter=()):
    if not stale:
        which = "; ".join(f"point {i}: run_time = {_shown(a)} there, {_shown(b)} in the study"
                          for i, [(_, a, b)] in shorter)
        return (f"study {study.name}: {len(shorter)} point(s) ran with a shorter run_time than the study now gives "
                f"({which}): --extend continues them from their checkpoints, --force reruns them (nothing was run)")
    lines = []
    for i, diffs in stale:
        what = "; ".join(f"{k} = {_shown(a)} there, {_shown(b)} in the study" for k, a, b in diffs)
        lines.append(f"  {os.path.join(study.point_dir(i), 'config.toml')} differs from the study's point {i}: {what}")
    return (f"study {study.name}: {len(stale)} point folder(s) hold runs of another configuration than the study "
            f"file now gives:\n" + "\n".join(lines) + "\nrun with --force to clear and rerun them, or give another "
            "--output folder (nothing was run)" + ("; --extend continues the points whose only change is a longer "
                                                   "run_time" if shorter else ""))


def _shown(v):
    return "(absent)" if v is None else repr(v) if isinstance(v, str) else f"{v}"


def run_study(study, quiet=False, analyse_only=False, remeasure=False, retry_failed=False, force=False, extend=False):
    """Runs the points not done yet (resuming a point from its checkpoint), measures each, then
    writes ``table.csv`` and the analysis's plots and fits. Returns the table (list of dicts).

    A point is done only when its recorded config.toml resolves to the study's configuration of
    that point (`mesocontact.config.RunConfig.differences`: every key but the run options
    threads and vtk and the labels name and why) and it was measured. A point folder holding a
    run of another configuration (the study file changed) refuses the whole study before
    anything runs (ValueError listing each key with both values), or with ``force`` is cleared
    and run again. ``remeasure`` measures the points done again from their stored snapshots. A
    point whose run fails (a blow-up) is recorded in its ``failed.txt`` and in ``failures.csv``
    and skipped when the study runs again (``retry_failed`` runs it afresh); the others go on.
    ``extend``: a point that ran this configuration with a shorter run_time (state "shorter")
    continues from the checkpoint its run left at its end, and is measured again over the longer
    run (what a run of the longer run_time gives, to the bit: tested); without it such a point is
    refused like a stale one (``force`` reruns it from the start)."""
    states = _clear_stale(study, force, extend)
    os.makedirs(study.output, exist_ok=True)
    with _files.written(os.path.join(study.output, "study.json"), "w") as f:
        json.dump({"name": study.name, "why": study.why, "analysis": study.analysis, "keys": study.keys,
                   "label": study.label, "points": study.swept}, f, indent=1)
    t_study = time.time()
    n, ran, failed = len(study.points), 0, []
    for i, rc in enumerate(study.points):
        d = study.point_dir(i)
        state = states[i][0]
        label = ", ".join(f"{k} = {v}" for k, v in study.swept[i].items())
        if state == "done":
            if remeasure:  # the measurements again, from the stored run
                with open(os.path.join(d, "measured.json")) as f:
                    wall = json.load(f).get("wall_seconds")
                _store(d, measure(d, rc.setup), wall, study.swept[i])
                if not quiet:
                    print(f"[{i + 1}/{n}] {label}: measured again", flush=True)
            elif not quiet:
                print(f"[{i + 1}/{n}] {label}: done before with this configuration, skipped", flush=True)
            continue
        if state == "failed" and (analyse_only or not retry_failed):  # listed in failures.csv in either case
            with open(os.path.join(d, "failed.txt")) as f:
                failed.append((i, label, f.read().strip()))
            if not quiet:
                print(f"[{i + 1}/{n}] {label}: failed before (see {d}/failed.txt; --retry-failed runs it again)", flush=True)
            continue
        if analyse_only:
            continue
        outcome = _run_point(study, i, rc, state, label, quiet)
        if outcome == "interrupted":
            return None
        if isinstance(outcome, tuple):  # the run failed
            failed.append((i, label, outcome[1]))
            continue
        if outcome is None:  # measuring it failed: a rerun measures it again
            continue
        ran += 1
        if not quiet:
            el = time.time() - t_study
            left = sum(1 for j in range(i + 1, n) if states[j][0] != "done")
            print(f"[{i + 1}/{n}] {label}: {outcome['wall_seconds']:.0f} s, steady = {outcome['steady']}, R_c(top) = "
                  f"{outcome['centre_top'] * 1e3:.1f} mm, mu = {outcome['mu_band']:.3f}; study: {el / 60:.1f} min so far, "
                  f"{left} point(s) left, ETA {left * el / ran / 60:.0f} min (at this session's mean)", flush=True)
    rows = table(study)
    with _files.written(os.path.join(study.output, "failures.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["point", "swept", "reason"])
        for i, label, why in failed:
            w.writerow([i, label, why])
    if rows:
        analyse(study, quiet=quiet)
    study.failed = failed
    return rows


def _clear_stale(study, force, extend):
    """Each point's (state, differences); refuses (ValueError naming every changed key) a study
    with a stale point, or a shorter one without ``extend``, unless ``force``, which clears them."""
    states = [study.state(i) for i in range(len(study.points))]
    stale = [(i, diffs) for i, (st, diffs) in enumerate(states) if st == "stale"]
    shorter = [(i, diffs) for i, (st, diffs) in enumerate(states) if st == "shorter"]
    if (stale or (shorter and not extend)) and not force:
        raise ValueError(_stale_message(study, stale, shorter))
    if force and not extend:
        stale += shorter
    for i, _ in stale:  # --force: the old runs go
        shutil.rmtree(study.point_dir(i))
        states[i] = ("new", [])
    return states


def _run_point(study, i, rc, state, label, quiet):
    """Runs (or resumes, or continues to a longer run_time) point i and measures it: its
    measurements (also stored as measured.json), "interrupted", ("failed", why) for a run that
    failed (its failed.txt says why), or None when the run finished but measuring it failed
    (measure_error.txt; the run is kept)."""
    n = len(study.points)
    d = study.point_dir(i)
    ckpt = os.path.join(d, "checkpoint.bin")
    if state == "shorter":  # measured again over the longer run; until then not done
        for name in ("measured.json", "measure_error.txt"):
            if os.path.exists(os.path.join(d, name)):
                os.remove(os.path.join(d, name))
    resume = ckpt if (state in ("started", "shorter") and _continuable(d)) else ""
    if not resume and os.path.exists(os.path.join(d, "wall_seconds.txt")):
        os.remove(os.path.join(d, "wall_seconds.txt"))  # a fresh attempt's wall time starts at 0
    if not quiet:
        verb = "continuing to the longer run_time" if state == "shorter" else "resuming" if resume else "running"
        print(f"[{i + 1}/{n}] {label}: {verb} in {d}", flush=True)
    record = (f"# study {study.name}, point {i} ({label}): the resolved configuration it ran with; alone: "
              f"mesocontact ringshear {os.path.join(d, 'config.toml')} --out DIR\n" + rc.to_toml())
    os.makedirs(d, exist_ok=True)
    t0 = time.time()
    try:  # its progress line; the point's folder is the study's own: a fresh attempt clears it
        s = bulk.run(rc.setup, d, threads=rc.threads, vtk=rc.vtk, resume=resume, quiet=quiet,
                     overwrite=not resume, records={"config.toml": record})
    except RuntimeError as e:  # a run that blew up: recorded, and the study goes on with its other points
        with _files.written(os.path.join(d, "failed.txt"), "w") as f:
            f.write(f"{e}\n")
        print(f"[{i + 1}/{n}] {label}: the run failed: {e}", file=sys.stderr, flush=True)
        return ("failed", str(e))
    wall = time.time() - t0 + _previous_wall(d)
    with _files.written(os.path.join(d, "wall_seconds.txt"), "w") as f:  # summed over resumed attempts
        f.write(f"{wall:.1f}\n")
    _write_json(os.path.join(d, "ran.json"), {  # what made this point, as it ran (the README states it)
        "command": getattr(study, "command", None) or f"mesocontact.study.run_study(Study({study.source!r}))",
        "study_file": study.source, "cores": os.cpu_count(), "threads": rc.threads or os.cpu_count(),
        "wall_seconds": wall, "finished": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
        "simulated_time": s["simulated_time"]})
    if s["interrupted"]:
        print(f"study {study.name}: interrupted in point {i}; run the same command again to resume", file=sys.stderr)
        return "interrupted"
    try:
        m = measure(d, rc.setup)
    except Exception as e:  # noqa: BLE001  the run is kept; a rerun measures it again without running
        with _files.written(os.path.join(d, "measure_error.txt"), "w") as f:
            f.write(f"{type(e).__name__}: {e}\n")
        print(f"[{i + 1}/{n}] {label}: the run finished but measuring it failed ({type(e).__name__}: {e}); "
              "run the study again to retry", file=sys.stderr, flush=True)
        return None
    _store(d, m, wall, study.swept[i])
    return m


def _previous_wall(d):
    p = os.path.join(d, "wall_seconds.txt")
    if not os.path.exists(p):
        return 0.0
    with open(p) as f:
        return float(f.read())


def _store(d, m, wall, swept):
    """A point's measurements, its wall time, swept values and what ran it (its ran.json: the
    command, the machine's cores, the threads) as its measured.json (the mark of a point done);
    a failed earlier measurement's note goes."""
    m["wall_seconds"] = wall
    m.update({f"swept:{k}": v for k, v in swept.items()})
    ran = os.path.join(d, "ran.json")
    if os.path.exists(ran):
        with open(ran) as f:
            r = json.load(f)
        m.update({"command": r.get("command"), "cores": r.get("cores"), "threads": r.get("threads")})
    _write_json(os.path.join(d, "measured.json"), m)
    if os.path.exists(os.path.join(d, "measure_error.txt")):
        os.remove(os.path.join(d, "measure_error.txt"))


def _write_json(path, d):
    def clean(v):
        if isinstance(v, (np.floating, float)):
            return float(v) if math.isfinite(v) else None
        if isinstance(v, (np.integer,)):
            return int(v)
        if isinstance(v, np.bool_):
            return bool(v)
        return v

    with _files.written(path, "w") as f:
        json.dump({k: clean(v) for k, v in d.items()}, f, indent=1)


def table(study):
    """The measured quantities of the points done (`Study.done`: run with the study's own
    configuration), one dict per point (also ``table.csv``)."""
    rows = []
    for i in range(len(study.points)):
        p = os.path.join(study.point_dir(i), "measured.json")
        if study.done(i):  # measured, and with this study's configuration of the point
            with open(p) as f:
                m = json.load(f)
            # the swept values as the study now names them (a key swept since the point ran: its value then,
            # which the done-state check found equal), and how settled its run was (its run.log)
            m.update({f"swept:{k}": v for k, v in study.swept[i].items()})
            if m.get("settle_kinetic_energy") is None:
                m["settle_kinetic_energy"] = _settled(study.point_dir(i))
            rows.append({"point": i, **{k: (float("nan") if v is None else v) for k, v in m.items()}})
    if rows:
        cols = list(dict.fromkeys(k for r in rows for k in r))
        with _files.written(os.path.join(study.output, "table.csv"), "w", newline="") as f:
            f.write(f"# study {study.name}: {study.why}\n")
            w = csv.DictWriter(f, cols, restval="")
            w.writeheader()
            for r in rows:
                w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    return rows


# ---- the measurements of one point ----

# the quantities measured again in each block of the window (their errors: the blocks' spread)
BLOCKED = ("centre_top", "width_top", "shift_top", "w_top", "gamma", "beta_centre", "mu_global", "mu_band", "nu_band",
           "F_v_band", "F_dev_band", "p_star_band", "inertial_number_band", "mean_force_band", "mean_force_eq_5_7",
           "strong_share_deviatoric", "tail_f0", "tail_alpha")


def block_count(n, per_block=4, most=6):
    """The number of consecutive blocks a window of ``n`` snapshots is split into: as many as hold
    ``per_block`` snapshots each, between 3 and ``most`` (0 when the window has fewer than 6)."""
    if n < 6:
        return 0
    return int(min(most, max(3, n // per_block)))


def block_errors(values):
    """The standard error of the mean of block values ``values`` (blocks x quantities, NaN where a
    block could not be measured): std(ddof=1)/sqrt(n) over each column's finite blocks (NaN with
    fewer than 3), and the lag-1 autocorrelation of the blocks pooled over the columns, which
    independent blocks keep near -1/n, its bias for n blocks (the blocking method of Flyvbjerg and
    Petersen, 1989); correlated blocks push it towards 1."""
    v = np.asarray(values, float)
    if v.ndim != 2:
        raise ValueError(f"block values must be a 2-d array (blocks x quantities), got shape {v.shape}")
    err = np.full(v.shape[1], np.nan)
    num = den = 0.0
    for j in range(v.shape[1]):
        x = v[:, j][np.isfinite(v[:, j])]
        err[j] = standard_error(x)
        if x.size >= 3:
            d = x - x.mean()
            if np.sum(d * d) > 0:
                num += float(np.sum(d[:-1] * d[1:]))
                den += float(np.sum(d * d))
    return err, (num / den if den > 0 else float("nan"))


def _band_of(ds, H, split_radius):
    """The band of one averaged Dataset at the surface and in the bulk (eq. 2.1-2.3, 5.5)."""

    nan = float("nan")
    out = {k: nan for k in ("centre_top", "centre_top_err", "width_top", "width_top_err", "shift_top", "height_top",
                            "beta_centre", "beta_centre_err", "w_top", "w_top_err", "gamma", "gamma_err")}
    notes = []
    band = cg.fit_band(ds, surface=H)  # heights above the surface are not fitted
    ok = band.ok
    if not ok.any():
        return band, out, ["no resolved band below the surface"]
    top = np.flatnonzero(ok).max()
    out.update(centre_top=band.centre[top], centre_top_err=band.centre_err[top], width_top=band.width[top],
               width_top_err=band.width_err[top], shift_top=split_radius - band.centre[top], height_top=band.z[top])
    try:
        wf = cg.fit_width_profile(band.z[ok], band.width[ok], H, band.width_err[ok])
        out.update(w_top=wf.w_top, w_top_err=wf.w_top_err, gamma=wf.gamma, gamma_err=wf.gamma_err)
    except (ValueError, RuntimeError) as e:
        notes.append(f"W(h) fit: {e}")
    try:
        b, be = fit_centre_profile(band.z[ok], band.centre[ok], H, split_radius, band.centre_err[ok])
        out.update(beta_centre=b, beta_centre_err=be)
    except (ValueError, RuntimeError) as e:
        notes.append(f"centre fit: {e}")
    return band, out, notes


# the band cells' fields (local.csv's columns) and their Dataset names
LOCAL_FIELDS = {"mu": "friction", "p_star": "p_star", "inertial_number": "inertial_number", "nu": "volume_fraction",
                "F_v": "fabric_volumetric", "F_dev": "fabric_deviatoric", "pressure": "pressure",
                "shear_rate": "shear_rate"}


def _rheology_of(ds, H, d, rotation_rate):
    """The band's cells (gamma_dot above eq. 6.4's threshold, `cg.band_threshold`, inside the
    packing), their medians and the global friction (eq. 6.7)."""
    nan = float("nan")
    thr = cg.band_threshold(rotation_rate)
    gd = np.nan_to_num(ds["shear_rate"].values)
    zz = np.broadcast_to(ds["z"].values[None, :], gd.shape)
    inside = (gd > thr) & np.isfinite(ds["pressure"].values) & (ds["pressure"].values > 0) & (zz < H - d) & (zz > d)
    out = {"band_cells": int(inside.sum())}
    for k, f in LOCAL_FIELDS.items():
        out[f"{k}_band"] = float(np.nanmedian(ds[f].values[inside])) if inside.any() else nan
    if inside.any():  # the global friction (eq. 6.7): the slope of tau = mu_global p through the band's cells
        tau, p = ds["shear_stress"].values[inside], ds["pressure"].values[inside]
        out["mu_global"] = float(np.nansum(tau * p) / np.nansum(p * p))
    else:
        out["mu_global"] = nan
    return inside, out


def _local_rows(ds, inside, block=None):
    rr = np.broadcast_to(ds["r"].values[:, None], inside.shape)
    zz = np.broadcast_to(ds["z"].values[None, :], inside.shape)
    lead = "" if block is None else f"{block},"
    return [lead + f"{rr[idx]:.6g},{zz[idx]:.6g}," + ",".join(f"{ds[v].values[idx]:.6g}" for v in LOCAL_FIELDS.values())
            for idx in zip(*np.nonzero(inside))]


def measure(run, setup):
    """The measured quantities of a finished ring-shear run folder (module docstring); values that
    cannot be measured (no band, a fit that does not converge) are NaN, with a reason in ``notes``.

    The window is also split into `block_count` consecutive blocks of snapshots, each averaged and
    measured alone: ``<quantity>_block_err`` (for the quantities of `BLOCKED`) is the standard error
    of the blocks' mean, ``blocks`` their number and ``block_lag1`` their pooled lag-1
    autocorrelation (`block_errors`); the band cells of each block go to ``local_blocks.csv``.
    """
    notes = []
    m = {"steady": False}
    opts = cg.options(os.path.join(run, "setup.json"), width="1d")
    items = cg.snapshots_of(run)  # files of a bulk run; dicts of a LAMMPS ring run (read once)
    sw = cg.steady_window(items, opts)
    # averaged: the steady window, and never the first half of the shearing (late times only, sec. 4.2)
    half = setup.settle_time + 0.5 * setup.run_time
    window = (max(sw.window[0], half), sw.window[1])
    m.update(steady=bool(sw.steady), steady_from=sw.window[0], window_start=window[0], window_end=window[1])
    # the window's snapshots, read once: the fields (the whole window's and each block's), the contact
    # network, the floor layer and the radii use them
    snaps = [bulk.read_snapshot(p) if isinstance(p, (str, os.PathLike)) else p for p in cg.snapshots_in(items, window)]
    ds = cg.coarse_grain(snaps, opts, quiet=True)
    m["snapshots_averaged"] = int(len(ds.attrs["times"]))
    d = float(ds.attrs["mean_diameter"])
    rs = setup.geometry.split_radius
    om = setup.geometry.rotation_rate
    radii = snaps[-1]["particles"]["radius"][snaps[-1]["particles"]["kind"] == 0]
    mass = float(np.mean(4 / 3 * math.pi * radii ** 3 * setup.density))
    m["mean_diameter"] = d
    m["kappa"] = mass * setup.gravity / (float(setup.law.k) * d)  # eq. 6.8
    H = cg.surface_height(ds)
    m["surface_height"] = H
    band, b, bnotes = _band_of(ds, H, rs)
    m.update(b)
    notes += bnotes
    band.to_csv(os.path.join(run, "band.csv"))  # eq. 2.1 at each height
    inside, rh = _rheology_of(ds, H, d, om)
    m.update(rh)
    with _files.written(os.path.join(run, "local.csv"), "w") as f:
        f.write("r,z," + ",".join(LOCAL_FIELDS) + "\n")
        f.writelines(row + "\n" for row in _local_rows(ds, inside))
    # contact network in the band, global Bond number (eq. 5.1, 5.3)
    network = _BandNetwork(setup.law.normal, d, setup.density)
    m["f_max"] = network.f_max
    try:
        net, scalars = network(snaps, ds)
        m.update(scalars)
        _write_network(run, net)
    except ValueError as e:
        notes.append(f"contact network: {e}")
    blocks, bnotes = _measure_blocks(run, snaps, opts, H, d, rs, om, network)
    m.update(blocks)
    notes += bnotes
    m["mean_force_layer"] = _layer_mean_force(snaps, d)
    m["bond_number"] = network.f_max / m["mean_force_layer"] if m["mean_force_layer"] > 0 else float("nan")  # eq. 5.3
    m["mobile_particles"] = int(radii.size)
    m["settle_kinetic_energy"] = _settled(run)
    if m["settle_kinetic_energy"] > 1e-3:
        notes.append(f"not at rest when the shearing started: kinetic energy per mobile particle "
                     f"{m['settle_kinetic_energy']:.3g} <m> g <d>")
    _plot_point(ds, band, os.path.join(run, "fields.png"), setup.name)
    m["notes"] = "; ".join(notes)
    return m


def measure_folder(run):
    """`measure` of one run folder outside a study: a bulk ring-shear run (config.toml beside its
    snapshots) or a LAMMPS ring run (``mesocontact export-lammps``, after lmp ran it: its
    source_config.toml, the set-up it continues, with the LAMMPS run's clock: the shearing from
    t = 0 to its run_time, the full ring). Returns (setup, measurements dict)."""
    from . import config, lammps

    if lammps.is_ring_folder(run):
        cfg = os.path.join(run, "source_config.toml")
        if not os.path.exists(cfg):
            raise ValueError(f"{run}: a LAMMPS ring folder without source_config.toml (exported before it was written): "
                             "export it again")
        with open(os.path.join(run, "setup.json")) as f:
            sj = json.load(f)
        setup = config.resolve(cfg).setup
        setup.settle_time, setup.run_time = 0.0, float(sj["run_time"])  # the LAMMPS clock (ring_snapshots)
        g = setup.geometry
        g.wedge_angle = float(sj["geometry"]["wedge_angle"])
        setup.geometry = g
    else:
        cfg = os.path.join(run, "config.toml")
        if not os.path.exists(cfg):
            raise ValueError(f"{run}: not a ring-shear run folder (no config.toml) nor a LAMMPS ring folder")
        setup = config.resolve(cfg).setup
    return setup, measure(run, setup)


class _BandNetwork:
    """The band's contact network of some snapshots and their Dataset, and its scalars; for a
    cohesive law with the law's largest attraction f_max (eq. 5.1) and its local Bond numbers."""

    def __init__(self, normal, mean_diameter, density):
        self.normal = normal
        self.cohesive = isinstance(normal, law_names["luding"]) and normal.parameters["kc"] > 0
        pair = Pair(mean_diameter / 2, density)
        self.f_max = float(normal.max_attraction(pair, 10 * normal.delta_max_p(pair))) if self.cohesive else 0.0

    def __call__(self, snapshots, dataset):
        nan = float("nan")
        net = cg.contact_network(snapshots, dataset, f_max=self.f_max or None, law=self.normal if self.cohesive else None)
        t = net.tail_fit
        return net, dict(mean_force_band=net.mean_normal_force, mean_force_eq_5_7=net.mean_force_eq_5_7,
                         strong_share_deviatoric=net.strong_share_deviatoric,
                         strong_share_fabric=net.strong_share_fabric, contacts_band=net.counts["all"],
                         tail_f0=t.f0 if t else nan, tail_f0_err=t.f0_err if t else nan,
                         tail_alpha=t.alpha if t else nan, tail_alpha_err=t.alpha_err if t else nan)


def _write_network(run, net):
    """force_pdf.csv (the PDFs by direction, eq. 5.8) and force_pressure.csv (<f> against p, eq.
    5.7, the signed forces and the local Bond numbers) of a point's contact network."""
    pd, td = net.pdf_by_direction, net.tangential_by_direction
    with _files.written(os.path.join(run, "force_pdf.csv"), "w") as f:
        np.savetxt(f, np.c_[net.pdf_normal[0], net.pdf_normal[1], net.pdf_tangential[1], pd["compressive"][1],
                            pd["tensile"][1], pd["neutral"][1], td["compressive"][1], td["tensile"][1],
                            td["neutral"][1], net.pdf_normal_local[1]], delimiter=",",
                   header="f_over_mean,pdf_normal,pdf_tangential,pdf_compressive,pdf_tensile,pdf_neutral,"
                          "pdf_tangential_compressive,pdf_tangential_tensile,pdf_tangential_neutral,"
                          "pdf_normal_local",
                   comments="", fmt="%.6g")
    lb = net.local_bond_number
    sp = net.sign_against_pressure
    cols = [net.force_against_pressure[0], net.force_against_pressure[1], net.force_against_pressure[2],
            lb.max_attraction, lb.simulation, sp[1], sp[2], sp[3], sp[4]]
    header = ("pressure,mean_force,mean_force_eq_5_7,max_attraction,bond_local_simulation,mean_positive,mean_negative,"
              "fraction_positive,fraction_negative")
    if lb.analytical is not None:
        cols += [lb.max_attraction_law, lb.analytical]
        header += ",max_attraction_law,bond_local_analytical"
    with _files.written(os.path.join(run, "force_pressure.csv"), "w") as f:
        np.savetxt(f, np.column_stack(cols), delimiter=",", header=header, comments="", fmt="%.6g")


def _measure_blocks(run, snaps, opts, H, d, rs, om, network):
    """The window in `block_count` consecutive blocks, each measured alone at the whole window's
    surface height H: ({<quantity>_block_err, blocks, block_snapshots, block_lag1}, notes); the
    blocks' band cells go to local_blocks.csv."""
    nan = float("nan")
    nb = block_count(len(snaps))
    edges = np.linspace(0, len(snaps), nb + 1).astype(int) if nb else []
    values, rows, notes = [], [], []
    for k in range(nb):
        part = slice(edges[k], edges[k + 1])
        dsb = cg.coarse_grain(snaps[part], opts, quiet=True)
        v = {}
        _, bb, _ = _band_of(dsb, H, rs)
        v.update(bb)
        ib, rb = _rheology_of(dsb, H, d, om)
        v.update(rb)
        rows += _local_rows(dsb, ib, block=k)
        try:
            v.update(network(snaps[part], dsb)[1])
        except ValueError:
            pass
        values.append([v.get(q, nan) for q in BLOCKED])
    err, lag1 = block_errors(values) if nb else (np.full(len(BLOCKED), nan), nan)
    m = {f"{q}_block_err": float(e) for q, e in zip(BLOCKED, err)}
    m.update(blocks=int(nb), block_snapshots=int(len(snaps) // nb) if nb else 0, block_lag1=float(lag1))
    if nb and np.isfinite(lag1) and lag1 > 0.5:
        notes.append(f"the blocks are correlated (lag-1 autocorrelation {lag1:.2f}): their errors are too small")
    if not nb:
        notes.append(f"{len(snaps)} snapshots: too few for block errors")
    with _files.written(os.path.join(run, "local_blocks.csv"), "w") as f:
        f.write("block,r,z," + ",".join(LOCAL_FIELDS) + "\n")
        f.writelines(row + "\n" for row in rows)
    return m, notes


def _settled(run):
    """The kinetic energy per mobile particle [<m> g <d>] when the run's shearing started, as its
    run.log says it (NaN for a run that did not log it)."""
    import re

    try:
        with open(os.path.join(run, "run.log")) as f:
            # (the first runs that logged it wrote "shearing from t = ... s; kinetic energy ...")
            found = re.findall(r"(?:settled at|shearing from) t = \S+ s[:;] kinetic energy per mobile particle (\S+) <m> g <d>",
                               f.read())
    except OSError:
        return float("nan")
    return float(found[-1]) if found else float("nan")


def _plot_point(ds, band, path, title):
    from matplotlib.figure import Figure  # a figure of its own: pyplot's state and backend untouched

    fig = Figure(figsize=(13, 3.4))
    axes = fig.subplots(1, 3)
    # robust colour scales (cg.color_limits), the cells above the surface masked
    titles = ("scaled angular velocity", "shear rate", "friction tau/p")
    for ax, name, what in zip(axes, ("omega", "shear_rate", "friction"), titles):
        cg.plot_field(ds, name, ax=ax, band=band)
        ax.set_title(what, fontsize=9)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    _files.save_figure(fig, path, dpi=70)


def _layer_mean_force(snaps, d, z0=3.0, z1=5.0):
    """<f_n> [N] of the contacts between mobile particles in the layer z0 <d> < z < z1 <d> (two
    diameters thick a few diameters above the bottom: the global Bond number's force, eq. 5.3),
    over snapshot dicts (bulk.read_snapshot)."""
    fs = []
    for s in snaps:
        p, c = s["particles"], s["contacts"]
        c = c[between_mobile(p, c)]
        z = p["position"][c["first"], 2] + 0.5 * c["branch"][:, 2]
        sel = (z > z0 * d) & (z < z1 * d)
        fs.append(c["normal_force"][sel])
    f = np.concatenate(fs) if fs else np.zeros(0)
    return float(np.abs(f).mean()) if f.size else float("nan")


def results_sources(study_files):
    """What the project README's results table is made of (`mesocontact.verdicts.results_table`):
    the output folders of the studies that are not of analysis "attribution", and the causes
    (`study_analysis.attribution_causes`) from those that are."""

    studies = [Study(f) for f in study_files]
    return ([s.output for s in studies if s.analysis != "attribution"],
            attribution_causes([s.output for s in studies if s.analysis == "attribution"]))
