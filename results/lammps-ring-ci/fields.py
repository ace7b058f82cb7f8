"""Every coarse-grained field of LAMMPS's full ring against the bulk engine's half ring or full
ring (and, with --one-rank, LAMMPS on 1 rank against 2), with errors from independent time blocks
and from realisations.

    PYTHONPATH=build/python /usr/bin/python3 results/lammps-ring-ci/fields.py WORKDIR SECONDS [LABEL KEY=VALUE...]
        [--from T0] [--block DT] [--interval DT] [--one-rank] [--realisations] [--cell half|full]

The ci preset (changed by the ringshear --set words KEY=VALUE, named LABEL in the output files)
is settled once and sheared SECONDS from that state by LAMMPS on 2 ranks (full ring, 18 copies
of the wedge) and by the bulk engine (--cell half: the periodic half ring, 9 copies, the default;
--cell full: the full ring, 18 copies, the cell LAMMPS runs; the output files then end in _full)
(rings.py; runs that exist in WORKDIR are reused). Each ring is coarse-grained whole (rz, the preset's kernel) per time block
of DT seconds (default 1) from T0 (default SECONDS / 4) to SECONDS; per cell the block-mean
difference D_b = L_b - F_b, its mean over the n blocks and that mean's standard error sd/sqrt(n)
give t = mean/SE, Student-distributed with n - 1 degrees of freedom where the rings agree:
chi2/dof = <t^2> is then (n - 1)/(n - 3) and 5% of the cells lie beyond the t-quantile 0.975.
The cells: volume fraction above 0.3 and the field finite in every block of both rings (cells
within a kernel width of each other are correlated: chi2/dof keeps its mean, not its spread).
Also per field: the difference of the field's mean over those cells, against its block SE (a
common shift of every cell, which the per-cell test is weak against), and the block SE with blocks
twice as long over the block SE (about 1 where the blocks are independent; above where not).
Writes fields_<SECONDS>s[_LABEL][_full].csv and .png beside this file, with --realisations
ensemble_*.csv, and cells_*.csv: every run of WORKDIR (the bulk wedge, half and full rings, LAMMPS
on 1 and 2 ranks, those present) with each field's mean over the same cells and 3 to SECONDS s.
"""
import argparse
import csv
import json
import os

import numpy as np
from scipy import stats

from mesocontact import cg
import rings

FIELDS = ("omega", "volume_fraction", "pressure", "shear_stress", "friction", "shear_rate", "coordination",
          "fabric_deviatoric")


def ring_blocks(folder, read, t_from, t_to, width):
    """block_fields of a run folder's snapshots (`read`(folder, t_from) gives them), kept in the
    folder as blocks_<t_from>_<t_to>_<width>.npz (the dumps are read once)."""
    cache = os.path.join(folder, f"blocks_{t_from:g}_{t_to:g}_{width:g}.npz")
    if os.path.exists(cache):
        z = np.load(cache)
        n = int(z["blocks"])
        return [{k: z[k][b] for k in FIELDS} | {"r": z["r"], "z": z["z"]} for b in range(n)]
    out = block_fields(read(folder, t_from), os.path.join(folder, "setup.json"), t_from, t_to, width)
    np.savez(cache, blocks=len(out), r=out[0]["r"], z=out[0]["z"], **{k: np.array([b[k] for b in out]) for k in FIELDS})
    return out


def block_fields(snaps, setup, t_from, t_to, width):
    """Per block (t_from + k width, t_from + (k + 1) width]: the whole-ring cg fields (dict name -> (nr, nz))."""
    edges = np.arange(t_from, t_to + 1e-9, width)
    out = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        b = [s for s in snaps if lo + 1e-9 < s["time"] <= hi + 1e-9]
        if not b:
            raise ValueError(f"no snapshot in the block ({lo:g}, {hi:g}] s")
        ds = cg.coarse_grain(b, setup=setup, quiet=True)
        out.append({f: np.asarray(ds[f].values, dtype=float) for f in FIELDS} | {"r": ds.r.values, "z": ds.z.values})
    return out


def compare(a, b, nu):
    """The block test of a against b (block_fields lists of the same blocks), field by field."""
    n = len(a)
    rows = []
    for f in FIELDS:
        A, B = np.array([x[f] for x in a]), np.array([x[f] for x in b])
        ok = (nu > 0.3) & np.all(np.isfinite(A), axis=0) & np.all(np.isfinite(B), axis=0)
        D = (A - B)[:, ok]
        m, se = D.mean(0), D.std(0, ddof=1) / np.sqrt(n)
        good = se > 0
        t = m[good] / se[good]
        q = stats.t.ppf(0.975, n - 1)
        whole = D.mean(1)  # per block, the difference of the field's mean over the cells
        # the block SE again with blocks twice as long (pairs of blocks merged)
        pairs = D[: 2 * (n // 2)].reshape(n // 2, 2, -1).mean(1)
        se2 = pairs.std(0, ddof=1) / np.sqrt(n // 2)
        rows.append({"field": f, "cells": int(good.sum()), "blocks": n,
                     "chi2_dof": float(np.mean(t ** 2)), "chi2_expected": (n - 1) / (n - 3),
                     "beyond_t975": float(np.mean(abs(t) > q)),
                     "mean_diff": float(whole.mean()), "mean_diff_se": float(whole.std(ddof=1) / np.sqrt(n)),
                     "mean_value": float(np.nanmean(B[:, ok])),
                     "se_ratio_2x": float(np.median(se2[good] / se[good]))})
    return rows


def ensemble(ls, bs, nu):
    """n realisations of each engine (lists of block_fields lists, each time-averaged): per
    field, the engines' difference D = mean(L) - mean(B) per cell against its variance from the
    realisations' spreads, var D = s_L^2/n_L + s_B^2/n_B (each engine's own sample variance,
    unpooled; for two each, (L1 - L2)^2/4 + (B1 - B2)^2/4); ratio = <D^2>/<var D> over the cells
    (about 1 where the engines agree: the difference is the realisations' scatter), and the same
    for the field's mean over the cells."""
    rows = []
    for f in FIELDS:
        L = np.array([np.mean([x[f] for x in blocks], axis=0) for blocks in ls])
        B = np.array([np.mean([x[f] for x in blocks], axis=0) for blocks in bs])
        ok = (nu > 0.3) & np.all(np.isfinite(L), axis=0) & np.all(np.isfinite(B), axis=0)
        L, B = L[:, ok], B[:, ok]
        D = L.mean(0) - B.mean(0)
        var = L.var(0, ddof=1) / len(L) + B.var(0, ddof=1) / len(B)
        mL, mB = L.mean(1), B.mean(1)  # each realisation's mean over the cells
        m = lambda a: float(np.mean(a))  # noqa: E731
        rows.append({"field": f, "cells": int(ok.sum()), "realisations": f"{len(L)}+{len(B)}",
                     "ratio": m(D ** 2) / m(var), "rms_diff": m(D ** 2) ** 0.5,
                     "rms_lammps_sd": m(L.var(0, ddof=1)) ** 0.5, "rms_bulk_sd": m(B.var(0, ddof=1)) ** 0.5,
                     "mean_diff": float(mL.mean() - mB.mean()),
                     "mean_diff_err": float((mL.var(ddof=1) / len(mL) + mB.var(ddof=1) / len(mB)) ** 0.5),
                     "mean_value": float(mB.mean())})
    return rows


# LAMMPS's realisations beyond the first two (2 ranks, 1 rank): (folder, ranks, what changes in
# the deck: rings.lammps_ring's keywords, in words); the same physics, another rounding
MORE_LAMMPS = (("ring2", 2, {"processors": "1 2 1"}, "split 1 2 1"),
               ("ring3", 2, {"newton": "off"}, "newton off"),
               ("ring4", 1, {"newton": "off"}, "newton off"),
               ("ring5", 1, {"sort": "500 0.0"}, "atoms sorted every 500 steps"),
               ("ring6", 1, {"newton": "off", "sort": "500 0.0"}, "newton off, sorted every 500 steps"),
               ("ring7", 1, {"sort": "2000 0.0"}, "atoms sorted every 2000 steps"),
               ("ring8", 2, {"processors": "2 1 1"}, "split 2 1 1"))
# (a variant that gives the bits of one before it, as "processors 1 2 1" where LAMMPS chose that
# grid for "* * 1", is skipped, saying so)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("work")
    ap.add_argument("seconds", type=float)
    ap.add_argument("label", nargs="?", default="")
    ap.add_argument("sets", nargs="*")
    ap.add_argument("--from", dest="t_from", type=float)
    ap.add_argument("--block", type=float, default=1.0)
    ap.add_argument("--interval", type=float, default=0.1)
    ap.add_argument("--one-rank", action="store_true")
    ap.add_argument("--realisations", type=int, nargs="?", const=2, default=0,
                    help="N realisations of each engine (2 to 8; the flag alone: 2) for the ensemble test: "
                         "LAMMPS on 2 ranks, on 1 rank, then as MORE_LAMMPS lists (another domain split, "
                         "force sum or atom order); the bulk ring as read and turned by 1 to N - 1 wedges")
    ap.add_argument("--cell", choices=("half", "full"), default="half",
                    help="the bulk engine's cell: the periodic half ring or the full ring")
    o = ap.parse_args()
    T, t0 = o.seconds, (o.t_from if o.t_from is not None else o.seconds / 4)
    here = os.path.dirname(os.path.abspath(__file__))
    tag = f"{T:g}s" + (f"_{o.label}" if o.label else "") + ("_full" if o.cell == "full" else "")
    span = np.pi if o.cell == "half" else 2 * np.pi
    settled = rings.settle(o.work, o.sets)
    ring = rings.lammps_ring(settled, os.path.join(o.work, "ring"), T, o.interval, ranks=2)
    half = rings.bulk_ring(settled, ring, os.path.join(o.work, o.cell), T, o.interval, span=span)
    L = ring_blocks(ring, rings.ring_snapshots, t0, T, o.block)
    F = ring_blocks(half, rings.bulk_snapshots, t0, T, o.block)
    nu = np.mean([x["volume_fraction"] for x in F], axis=0)
    table = [(f"lammps_2_ranks-bulk_{o.cell}_ring", r) for r in compare(L, F, nu)]
    if o.realisations and not 2 <= o.realisations <= 2 + len(MORE_LAMMPS):
        ap.error(f"--realisations {o.realisations}: 2 to {2 + len(MORE_LAMMPS)}")
    if o.one_rank or o.realisations:
        ring1 = rings.lammps_ring(settled, os.path.join(o.work, "ring1"), T, o.interval, ranks=1)
        L1 = ring_blocks(ring1, rings.ring_snapshots, t0, T, o.block)
        table += [("lammps_1_rank-lammps_2_ranks", r) for r in compare(L1, L, nu)]
    if o.realisations:
        half1 = rings.bulk_ring(settled, ring, os.path.join(o.work, o.cell + "1"), T, o.interval, span=span, turn=1)
        F1 = ring_blocks(half1, rings.bulk_snapshots, t0, T, o.block)
        table += [(f"bulk_{o.cell}_ring_turned-bulk_{o.cell}_ring", r) for r in compare(F1, F, nu)]
        ls, bs = [L, L1], [F, F1]
        used = ["ring", "ring1"]
        for name, ranks, change, _ in MORE_LAMMPS:
            if len(ls) == o.realisations:
                break
            blocks = ring_blocks(rings.lammps_ring(settled, os.path.join(o.work, name), T, o.interval, ranks=ranks,
                                                   **change), rings.ring_snapshots, t0, T, o.block)
            same = [u for u, b in zip(used, ls) if all(np.array_equal(x[f], y[f], equal_nan=True)
                                                       for x, y in zip(blocks, b) for f in FIELDS)]
            if same:  # e.g. the grid LAMMPS chose for "processors * * 1" anyway: the same bits
                print(f"{name} ({change}) is the same run as {same[0]}, bit for bit: not another realisation")
                continue
            ls.append(blocks)
            used.append(name)
        if len(ls) < o.realisations:
            raise SystemExit(f"only {len(ls)} distinct LAMMPS realisations in MORE_LAMMPS")
        for k in range(2, o.realisations):
            bs.append(ring_blocks(rings.bulk_ring(settled, ring, os.path.join(o.work, f"{o.cell}{k}"), T, o.interval,
                                                  span=span, turn=k), rings.bulk_snapshots, t0, T, o.block))
        print("LAMMPS's realisations:", ", ".join(used))
        ens = ensemble(ls, bs, nu)
        name = f"ensemble_{tag}.csv" if o.realisations == 2 else f"ensemble{o.realisations}_{tag}.csv"
        with open(os.path.join(here, name), "w") as f:
            keys = list(ens[0])
            f.write(",".join(keys) + "\n")
            for r in ens:
                f.write(",".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n")
        print(f"ensemble test ({o.realisations} realisations per engine, time-averaged): <D^2>/<var D>, "
              "about 1 where they agree")
        for r in ens:
            print(f"  {r['field']:18s} cells {r['cells']:4d}  ratio {r['ratio']:6.2f}  rms D {r['rms_diff']:.3e}  "
                  f"rms sd LAMMPS {r['rms_lammps_sd']:.3e}  rms sd bulk {r['rms_bulk_sd']:.3e}  "
                  f"mean D {r['mean_diff']:+.3e} +- {r['mean_diff_err']:.1e} (mean {r['mean_value']:.3e})")
    keys = list(table[0][1])
    with open(os.path.join(here, f"fields_{tag}.csv"), "w") as f:
        f.write("comparison," + ",".join(keys) + "\n")
        for name, r in table:
            f.write(name + "," + ",".join(f"{r[k]:.6g}" if isinstance(r[k], float) else str(r[k]) for k in keys) + "\n")
    print(f"{T:g} s, blocks of {o.block:g} s from {t0:g} s ({len(L)} blocks); chi2/dof expected "
          f"{(len(L) - 1) / (len(L) - 3):.2f} where they agree, 5% beyond t975")
    for name, r in table:
        print(f"{name:32s} {r['field']:18s} cells {r['cells']:4d}  chi2/dof {r['chi2_dof']:6.2f}  beyond {r['beyond_t975']:.3f}"
              f"  mean diff {r['mean_diff']:+.3e} +- {r['mean_diff_se']:.1e} (mean {r['mean_value']:.3e})"
              f"  SE(2x)/SE {r['se_ratio_2x']:.2f}")
    plot(L, F, nu, T, t0, os.path.join(here, f"fields_{tag}.png"), f"bulk, {o.cell} ring")
    cells(o.work, t0, T, o.block, nu, os.path.join(here, f"cells_{tag}.csv"))


def wedge_snapshots(folder, t_min):
    """The bulk wedge's snapshots (rings.bulk_wedge: a resumed run, its clock from the start of
    settling) at shearing time > t_min, their times counted from the start of shearing."""
    with open(os.path.join(folder, "setup.json")) as f:
        t0 = json.load(f)["settle_time"]
    snaps = rings.bulk_snapshots(folder, t_min, t0)
    for s in snaps:
        s["time"] -= t0
    return snaps


TURNS = ("", "one wedge", "two wedges", "three wedges", "four wedges", "five wedges", "six wedges", "seven wedges")
# every run a WORKDIR may hold: (folder, what, its snapshot reader)
RUNS = ((("wedge", "bulk, the preset's periodic wedge", wedge_snapshots),)
        + tuple((f"{cell}{k or ''}", f"bulk, {what}" + (f" turned by {TURNS[k]}" if k else ""), rings.bulk_snapshots)
                for cell, what, n in (("half", "periodic half ring", 2), ("full", "full ring", len(TURNS)))
                for k in range(n))
        + (("ring", "LAMMPS, full ring, 2 ranks", rings.ring_snapshots),
           ("ring1", "LAMMPS, full ring, 1 rank", rings.ring_snapshots))
        + tuple((name, f"LAMMPS, full ring, {ranks} rank{'s' if ranks > 1 else ''}, {what}", rings.ring_snapshots)
                for name, ranks, _, what in MORE_LAMMPS))


def cells(work, t0, T, width, nu, path):
    """Each run of `work` present (RUNS; the wedge's cg grid is the rings'), each field's mean over
    the cells with nu > 0.3 that are finite in every run, time-averaged over t0-T: the engines and
    the periodic cells side by side (one realisation per row)."""
    have = [(k, what, read) for k, what, read in RUNS if os.path.exists(os.path.join(work, k, "setup.json"))]
    means = {k: {f: np.mean([b[f] for b in ring_blocks(os.path.join(work, k), read, t0, T, width)], axis=0)
                 for f in FIELDS} for k, _, read in have}
    rows = []
    for f in FIELDS:
        ok = nu > 0.3
        for k in means:
            ok &= np.isfinite(means[k][f])
        rows += [(k, what, f, int(ok.sum()), float(np.mean(means[k][f][ok]))) for k, what, _ in have]
    with open(path, "w", newline="") as out:
        w = csv.writer(out)  # `what` holds commas: quoted
        w.writerow(("run", "what", "field", "cells", "mean"))
        w.writerows((k, what, f, n, f"{m:.6g}") for k, what, f, n, m in rows)
    print("each run's mean over the common cells:")
    for f in FIELDS:
        print(f"  {f:18s} " + "  ".join(f"{k} {m:.4g}" for k, _, g, _, m in rows if g == f))


def plot(L, F, nu, T, t0, path, bulk_name="bulk, half ring"):
    """omega, nu, p and mu against r at half the filling height: block means +- block SE."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    r, z = F[0]["r"], F[0]["z"]
    zc = z[np.argmax(np.nanmax(nu, axis=0) < 0.3)] / 2 if np.any(np.nanmax(nu, axis=0) < 0.3) else z.mean()
    iz = int(np.argmin(abs(z - zc)))
    fig, axes = plt.subplots(2, 2, figsize=(8, 5.6), sharex=True)
    for ax, f, lab in zip(axes.flat, ("omega", "volume_fraction", "pressure", "friction"),
                          ("omega / Omega", "volume fraction", "pressure [Pa]", "mu = tau / p")):
        for blocks, name, col in ((L, "LAMMPS, full ring, 2 ranks", "C0"), (F, bulk_name, "C1")):
            v = np.array([b[f][:, iz] for b in blocks])
            ok = nu[:, iz] > 0.3
            ax.errorbar(r[ok], v.mean(0)[ok], yerr=(v.std(0, ddof=1) / np.sqrt(len(v)))[ok], color=col, lw=0.9,
                        capsize=2, label=name)
        ax.set_ylabel(lab)
    for ax in axes[1]:
        ax.set_xlabel("r [m]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"z = {z[iz] * 1e3:.0f} mm, {t0:g}-{T:g} s of shearing, {len(L)} blocks (error: block SE)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
