"""The ci preset sheared 2 s from one settled state three ways: by the bulk engine on its 20 deg
periodic wedge and on a periodic half ring (9 copies of the wedge: the engine's widest wedge),
and by LAMMPS with pair_style mesocontact on the full ring (18 copies, 2 MPI ranks). Compared:
the angular velocity omega(r)/Omega of the coarse-grained field, time-averaged over the second
second of shearing, at three heights, each ring cut into 20 deg sectors (the sectors' spread is
the statistical error; they start identical, so it is a lower bound early in a run).

    PYTHONPATH=build/python /usr/bin/python3 results/lammps-ring-ci/compare.py WORKDIR [SECONDS [LABEL KEY=VALUE...]]

SECONDS of shearing (default 2), averaged over the second half; KEY=VALUE: ringshear --set keys
changing the preset (the law, say), LABEL naming them in the output files. WORKDIR receives the
run folders (not committed); this folder gets compare_<SECONDS>s[_LABEL].csv and .png.
"""
import json
import os
import sys

import numpy as np

from mesocontact import cg
import rings

here = os.path.dirname(os.path.abspath(__file__))
work = sys.argv[1] if len(sys.argv) > 1 else "/tmp/lammps-ring-ci"
T = float(sys.argv[2]) if len(sys.argv) > 2 else 2.0
label = sys.argv[3] if len(sys.argv) > 3 else ""
tag = f"{T:g}s" + (f"_{label}" if label else "")
settled = rings.settle(work, sys.argv[4:])
wedge = rings.bulk_wedge(settled, os.path.join(work, "wedge"), T)
ring = rings.lammps_ring(settled, os.path.join(work, "ring"), T, 0.05, ranks=2)
# the bulk engine on a periodic half ring (its widest wedge, pi: 9 of the 18 copies LAMMPS starts from)
half = rings.bulk_ring(settled, ring, os.path.join(work, "half"), T, 0.05, span=np.pi)
setup = json.load(open(os.path.join(settled, "setup.json")))
theta, t0 = setup["geometry"]["wedge_angle"], setup["settle_time"]
copies = int(round(2 * np.pi / theta))

# the bulk wedge: snapshots of the second half of the shearing
snaps_b = rings.bulk_snapshots(wedge, T / 2, t0)
db = cg.coarse_grain(snaps_b, setup=os.path.join(settled, "setup.json"), quiet=True)


def sector(snap, k):
    """Sector k of a full-ring snapshot, turned back onto the wedge [0, theta)."""
    p = snap["particles"]
    phi = np.mod(np.arctan2(p["position"][:, 1], p["position"][:, 0]), 2 * np.pi)
    keep = (phi >= k * theta) & (phi < (k + 1) * theta)
    idx = np.full(len(p), -1)
    idx[keep] = np.arange(keep.sum())
    c, s = np.cos(-k * theta), np.sin(-k * theta)

    def turn(v):
        out = v.copy()
        out[:, 0], out[:, 1] = c * v[:, 0] - s * v[:, 1], s * v[:, 0] + c * v[:, 1]
        return out

    q = p[keep].copy()
    for f in ("position", "velocity", "spin"):
        q[f] = turn(q[f])
    con = snap["contacts"]
    ck = con[keep[con["first"]]].copy()
    ck["first"] = idx[ck["first"]]
    # a partner outside the sector: index 0 (only the branch vector is read); walls keep -1 - w
    ck["second"] = np.where(ck["second"] < 0, ck["second"], np.maximum(idx[np.maximum(ck["second"], 0)], 0))
    ck["force"], ck["branch"] = turn(ck["force"]), turn(ck["branch"])
    return {"time": snap["time"], "rotation_rate": snap["rotation_rate"], "particles": q, "contacts": ck,
            "walls": snap["walls"]}


snaps_l = rings.ring_snapshots(ring, T / 2)
snaps_f = rings.bulk_snapshots(half, T / 2)


def by_sector(snaps, n=copies):
    return [cg.coarse_grain([sector(s, k) for s in snaps], setup=os.path.join(settled, "setup.json"), quiet=True)
            for k in range(n)]


sectors = by_sector(snaps_l)
om_l = np.array([d.omega.values for d in sectors])
nu_l = np.array([d.volume_fraction.values for d in sectors])
om_f = np.array([d.omega.values for d in by_sector(snaps_f, copies // 2)])
r, z = db.r.values, db.z.values
rows = ["z_m,r_m,omega_bulk_wedge,omega_bulk_ring,omega_bulk_ring_sd,omega_lammps_ring,omega_lammps_ring_sd,"
        "ring_diff_over_se,wedge_diff_over_sd"]
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(6.4, 4.2))
chi_ring = chi_wedge = 0.0
dof = 0
for zk, col in zip((0.25, 0.5, 0.75), ("C0", "C1", "C2")):
    iz = int(np.argmin(abs(z - zk * setup["fill_height"])))
    ob = db.omega.values[:, iz]
    of, sf = om_f[:, :, iz].mean(0), om_f[:, :, iz].std(0, ddof=1)
    ol, sl = om_l[:, :, iz].mean(0), om_l[:, :, iz].std(0, ddof=1)
    se = np.sqrt(sf ** 2 / (copies // 2) + sl ** 2 / copies)  # the two sector means' standard error
    ok = (db.volume_fraction.values[:, iz] > 0.3) & (se > 0) & (sf > 0)
    d_ring = (ol - of) / np.where(se > 0, se, np.nan)
    d_wedge = (ob - of) / np.where(sf > 0, sf * np.sqrt(1 + 1 / copies), np.nan)  # one sector against the mean
    chi_ring += np.nansum(d_ring[ok] ** 2)
    chi_wedge += np.nansum(d_wedge[ok] ** 2)
    dof += int(ok.sum())
    for i in np.nonzero(ok)[0]:
        rows.append(f"{z[iz]:.5g},{r[i]:.5g},{ob[i]:.6g},{of[i]:.6g},{sf[i]:.6g},{ol[i]:.6g},{sl[i]:.6g},"
                    f"{d_ring[i]:.4g},{d_wedge[i]:.4g}")
    lab = f"z = {z[iz] * 1e3:.0f} mm"
    ax.plot(r[ok], ob[ok], "o", color=col, ms=3.5, label=f"bulk, 20 deg wedge, {lab}")
    ax.plot(r[ok], of[ok], "--", color=col, lw=1.2, label=f"bulk, half ring, {lab}")
    ax.errorbar(r[ok], ol[ok], yerr=sl[ok], color=col, lw=0.8, capsize=2, label=f"LAMMPS, full ring (sector sd), {lab}")
ax.axvline(setup["geometry"]["split_radius"], color="0.6", lw=0.8, ls=":")
ax.set_xlabel("r [m]")
ax.set_ylabel(f"omega / Omega, {T / 2:g}-{T:g} s of shearing")
ax.legend(fontsize=6)
fig.tight_layout()
fig.savefig(os.path.join(here, f"compare_{tag}.png"), dpi=120)
with open(os.path.join(here, f"compare_{tag}.csv"), "w") as f:
    f.write("\n".join(rows) + "\n")
print(f"LAMMPS full ring against the bulk half ring: chi2/dof = {chi_ring:.1f}/{dof} = {chi_ring / dof:.2f}")
print(f"bulk wedge against the bulk half ring: chi2/dof = {chi_wedge:.1f}/{dof} = {chi_wedge / dof:.2f}")
