"""Settles the demo filling over kappa = <m> g/(kn <d>) (eq. 6.8) with free fall and with the bounded
insertion speed (settle_overlap), and records whether it survives, its largest overlaps and how
settled it is after 3 s (bulk/README.md, "Filling").

    PYTHONPATH=build/python /usr/bin/python3 results/filling-softness/scan.py WORKDIR   (~20 min on 1 core)

writes scan.csv beside this file; the run folders go to WORKDIR.
"""
import math
import os
import subprocess
import sys

import numpy as np

from mesocontact import bulk

HERE = os.path.dirname(os.path.abspath(__file__))
POINTS = [(100, 9.81), (10, 9.81), (20, 39.24), (10, 50), (5, 50), (3.4, 50)]  # (kn [N/m], g [m/s^2])
OVERLAPS = (0.0, 0.5, 0.2)


def main(work):
    rows = ["preset,kn,g,settle_overlap,kappa,status,max_overlap_over_a,p99_overlap_over_a,ekin_per_particle_mgd"]
    s = bulk.preset("demo")
    mean_mass = s.density * 4 / 3 * math.pi * 1.326 * s.mean_radius ** 3  # <a^3> = 1.326 a^3 for a in [a/sqrt2, sqrt2 a]
    for k, g in POINTS:
        dt = s.time_step * math.sqrt(100.0 / k)  # t_c/50 of the mean pair at every kn
        kappa = mean_mass * g / (k * 2 * s.mean_radius)
        for ov in OVERLAPS:
            d = os.path.join(work, f"demo-{k}-{g}-{ov}")
            cmd = [sys.executable, "-m", "mesocontact", "ringshear", "--preset", "demo", "--set", f"law.k={k}",
                   "--set", f"law.kt={2 / 7 * k}", "--set", f"time_step={dt}", "--set", f"gravity={g}",
                   "--set", "run_time=0", "--set", "settle_time=3", "--set", f"settle_overlap={ov}", "--set", "vtk=false",
                   "--set", "threads=1", "--overwrite", "--out", d]
            r = subprocess.run(cmd, capture_output=True, text=True)
            status, worst, p99, ekin = "ok", math.nan, math.nan, math.nan
            if r.returncode != 0:
                status = "blew up: " + r.stderr.strip().splitlines()[-1].split("run failed: ")[-1][:150].replace(",", ";")
            else:
                sim = bulk.Simulation.load(os.path.join(d, "checkpoint.bin"), threads=1)
                c = sim.contacts()
                radius = dict(zip(sim.ids.tolist(), sim.radii.tolist()))
                a = np.array([min(radius[i], radius[j]) if j >= 0 else radius[i] for i, j in zip(c["first"], c["second"])])
                rel = c["overlap"] / a
                worst, p99 = rel.max(), np.quantile(rel, 0.99)
                ekin = sim.energies()["kinetic"] / (sim.kinds == 0).sum() / (mean_mass * g * 2 * s.mean_radius)
            rows.append(f"demo,{k},{g},{ov},{kappa:.3g},{status},{worst:.3f},{p99:.3f},{ekin:.3g}")
            print(rows[-1], flush=True)
    with open(os.path.join(HERE, "scan.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "filling-scan")
