"""The numbers of this folder's README table, from a `demo` run folder (see README.md).

    PYTHONPATH=build/python /usr/bin/python3 results/cg-demo-12s/analyse.py /tmp/demo12

Writes band.csv and fields.png here (the erf fit at each height, the fields with R_c and W) and
prints each measured quantity of the table. The surface height H_s is where the volume fraction,
averaged over r, falls below half its value in the lower half of the packing; the band's width
profile (eq. 2.3) is fitted below it, and R_s - R_c is read at the highest fitted height below it.
"""
import os
import sys

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from mesocontact import cg  # noqa: E402


def main(run):
    here = os.path.dirname(os.path.abspath(__file__))
    opts = cg.options(os.path.join(run, "setup.json"), width="1d")
    sw = cg.steady_window(run, opts)
    print(f"steady window {sw.window[0]:.3g}-{sw.window[1]:.3g} s ({'steady' if sw.steady else 'NOT steady'})")
    ds = cg.coarse_grain(run, opts, window=sw.window, quiet=True)
    band = cg.fit_band(ds)
    band.to_csv(os.path.join(here, "band.csv"))
    H_s = cg.surface_height(ds)  # the band is fitted below it (cg.fit_band)
    ok = band.ok & (band.z < H_s)
    top = np.flatnonzero(ok).max()
    rs = float(ds.attrs.get("split_radius", 0.085))
    print(f"surface H_s = {H_s * 1e3:.1f} mm")
    print(f"R_c floor -> top: {band.centre[ok][0] * 1e3:.1f} -> {band.centre[top] * 1e3:.1f} mm")
    print(f"W floor -> top: {band.width[ok][0] * 1e3:.1f} -> {band.width[top] * 1e3:.1f} mm")
    wf = cg.fit_width_profile(band.z[ok], band.width[ok], H_s, band.width_err[ok])
    print(f"W(h) fit: W_top = {wf.w_top * 1e3:.2f} +- {wf.w_top_err * 1e3:.2f} mm, gamma = {wf.gamma:.3f} +- {wf.gamma_err:.3f}")
    d = rs - band.centre[top]
    print(f"R_s - R_c at the top = {d * 1e3:.1f} mm (c = {d / H_s ** 2.5:.0f} in R_s - R_c = c H^2.5)")
    snaps = [s for s in cg.snapshots_of(run)]
    times = ds.attrs["times"]
    snaps = snaps[-len(times):][-20:]
    net = cg.contact_network(snaps, ds)
    print(net)
    if net.tail_fit is not None:
        t = net.tail_fit
        print(f"tail: f0 = {t.f0:.2f} +- {t.f0_err:.2f}, alpha = {t.alpha:.2f} +- {t.alpha_err:.2f}")
    print(f"<f_n> = {net.mean_normal_force * 1e3:.2f} mN, eq. 5.7 {net.mean_force_eq_5_7 * 1e3:.2f} mN")
    print(f"strong share of the deviatoric stress {net.strong_share_deviatoric:.2f}")
    om = float(ds.attrs["rotation_rate"])
    inside = np.nan_to_num(ds["shear_rate"].values) > cg.band_threshold(om)  # eq. 6.4
    for k in ("friction", "inertial_number", "p_star"):
        print(f"median {k} inside the band: {np.nanmedian(ds[k].values[inside]):.3g}")
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5))
    titles = {"omega": "scaled angular velocity", "volume_fraction": "volume fraction", "pressure": "pressure",
              "friction": "friction tau/p", "shear_rate": "shear rate", "fabric_deviatoric": "structural anisotropy F_dev"}
    for ax, (name, what) in zip(axes.flat, titles.items()):
        cg.plot_field(ds, name, ax=ax, band=band)
        ax.set_title(what)
    fig.tight_layout()
    fig.savefig(os.path.join(here, "fields.png"), dpi=90)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "/tmp/demo12")
