"""The band's contact density F_v and anisotropy F_dev against the shear during one contact.

Eq. 6.16 has F_dev rising towards its rigid-limit value as p* falls; at Omega/2pi = 0.05 1/s our
stiff points (kn = 1e4, 1e5 N/m) instead lose contacts: F_v (the trace of the fabric, the contact
number density) falls from 1.37 at kn = 1e2 to 0.21 at kn = 1e5, and F_dev with it. A contact
lasts t_c ~ sqrt(<m>/kn); during it the shear moves a neighbour by shear_rate t_c <d>, against an
overlap of about p* <d> (eq. 6.11). Their ratio squared is, up to a constant,

    I^2 / p*  =  (shear_rate <d>)^2 rho / p  *  kn / (p <d>)  ~  (shear_rate t_c)^2 / p*,

so I^2/p* >> 1 means contacts that are broken by the shear before they load: collisions, not
enduring contacts (the quasi-static regime needs I^2/p* << 1 as well as I << 1). This script
reads every ch. 6 point's committed band cells (`points/NN/local.csv`) and band medians
(`measured.json`) and writes

    contact_time.csv  per point: the swept values, I, p*, I^2/p*, F_v, F_dev, F_dev/F_v, mu, nu
    contact_time.png  F_v and F_dev/F_v of the band medians against I^2/p*, by the line swept

and prints the least-squares fit F_v = c0 + c_p ln p* + c_I ln I over all band cells with the
variance explained by ln p*, ln I and ln(I^2/p*) alone.

    /usr/bin/python3 results/ch6-softness-gravity-rate/contact_time.py     (from the repository root)
"""
import csv
import json
import os
import tomllib

import matplotlib
matplotlib.use("Agg")  # a script: it writes a file and shows nothing
import matplotlib.pyplot as plt
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
POINTS = os.path.join(HERE, "points")
REFERENCE = {"k": 100.0, "gravity": 9.81, "omega": 0.05}  # the reference point of the three lines


def points():
    """Each measured point: (name, swept values, band medians, band cells)."""
    for name in sorted(os.listdir(POINTS)):
        folder = os.path.join(POINTS, name)
        if not name.isdigit() or not os.path.exists(os.path.join(folder, "measured.json")):
            continue
        with open(os.path.join(folder, "config.toml"), "rb") as f:
            config = tomllib.load(f)
        with open(os.path.join(folder, "measured.json")) as f:
            measured = json.load(f)
        swept = {"k": config["law"]["k"], "gravity": config["gravity"],
                 "omega": config["geometry"]["rotation_rate"] / (2 * np.pi)}
        cells = np.genfromtxt(os.path.join(folder, "local.csv"), delimiter=",", names=True)
        yield name, swept, measured, cells


def line_of(swept):
    """Which of the three lines through the reference point a point lies on."""
    changed = [k for k in REFERENCE if not np.isclose(swept[k], REFERENCE[k])]
    if not changed:
        return "reference"
    return {"k": "kn", "gravity": "g", "omega": "Omega"}[changed[0]] if len(changed) == 1 else "kn and g"


def r2(x, y):
    design = np.column_stack([np.ones_like(y)] + list(x))
    c = np.linalg.lstsq(design, y, rcond=None)[0]
    return c, 1 - np.sum((design @ c - y) ** 2) / np.sum((y - y.mean()) ** 2)


def main():
    rows, all_cells = [], []
    for name, swept, m, cells in points():
        ratio = m["inertial_number_band"] ** 2 / m["p_star_band"]
        rows.append({"point": name, "kn": swept["k"], "g": swept["gravity"], "omega_over_2pi": swept["omega"],
                     "line": line_of(swept), "I": m["inertial_number_band"], "p_star": m["p_star_band"],
                     "I2_over_p_star": ratio, "F_v": m["F_v_band"], "F_dev": m["F_dev_band"],
                     "F_dev_over_F_v": m["F_dev_band"] / m["F_v_band"], "mu": m["mu_band"], "nu": m["nu_band"]})
        all_cells.append(cells)
    with open(os.path.join(HERE, "contact_time.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in row.items()})
    for row in sorted(rows, key=lambda r: r["I2_over_p_star"]):
        print(f"point {row['point']} ({row['line']:9s}) I^2/p* {row['I2_over_p_star']:9.4g}  F_v {row['F_v']:.3f}  "
              f"F_dev {row['F_dev']:.3f}  F_dev/F_v {row['F_dev_over_F_v']:.3f}  mu {row['mu']:.3f}")

    cells = np.concatenate(all_cells)
    cells = cells[(cells["p_star"] > 0) & (cells["inertial_number"] > 0)]
    lp, li = np.log(cells["p_star"]), np.log(cells["inertial_number"])
    for field in ("F_v", "F_dev"):
        c, both = r2([lp, li], cells[field])
        alone = {lab: r2([x], cells[field])[1] for lab, x in (("ln p*", lp), ("ln I", li), ("ln I^2/p*", 2 * li - lp))}
        print(f"{field} over {cells.size} band cells: c_p = {c[1]:.4f}, c_I = {c[2]:.4f} (c_I/c_p = {c[2] / c[1]:.2f}; "
              f"-2 for I^2/p*), R^2 {both:.3f}; alone: " + ", ".join(f"{k} {v:.3f}" for k, v in alone.items()))

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.6), constrained_layout=True)
    for line, marker in (("reference", "*"), ("kn", "o"), ("g", "s"), ("Omega", "^"), ("kn and g", "D")):
        sel = [r for r in rows if r["line"] == line]
        if not sel:
            continue
        x = [r["I2_over_p_star"] for r in sel]
        axes[0].plot(x, [r["F_v"] for r in sel], marker, label=line)
        axes[1].plot(x, [r["F_dev_over_F_v"] for r in sel], marker, label=line)
        for r in sel:
            axes[0].annotate(r["point"], (r["I2_over_p_star"], r["F_v"]), fontsize=7,
                             xytext=(3, 3), textcoords="offset points")
    for ax, label in zip(axes, ("band F_v", "band F_dev / F_v")):
        ax.set_xscale("log")
        ax.set_xlabel("I$^2$ / p*  (shear during a contact, squared, over the overlap)")
        ax.set_ylabel(label)
    axes[0].legend(title="line swept", fontsize=8)
    fig.savefig(os.path.join(HERE, "contact_time.png"), dpi=120)


if __name__ == "__main__":
    main()
