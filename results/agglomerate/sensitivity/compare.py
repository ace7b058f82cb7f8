"""Agglomerate run folders side by side: the sintered and released states, and per test common to
all of them the measures of mesocontact.agglomerate.measures (markdown tables on stdout).

    PYTHONPATH=build/python /usr/bin/python3 results/agglomerate/sensitivity/compare.py \\
        results/agglomerate/thesis results/agglomerate/sensitivity/{seed2,sigma0.1,L2a}
"""
import os
import sys

from mesocontact import agglomerate as ag


def main(folders):
    runs = {os.path.basename(os.path.normpath(f)): ag.read(f) for f in folders}
    print("| run | sintered nu, C | released nu, C |")
    print("|---|---|---|")
    for name, r in runs.items():
        cells = [f"{r.stages[k].solid_fraction:.3f}, {r.stages[k].coordination:.2f}" if k in r.stages else "-"
                 for k in ("sintered", "released")]
        print(f"| {name} | " + " | ".join(cells) + " |")
    common = set.intersection(*({lp.name for lp in r.loops} for r in runs.values()))
    print()
    print("| test | run | strength (at D) | slope per cycle [k_p] | peak per cycle | F at return | wall contacts at return |")
    print("|---|---|---|---|---|---|---|")
    for test in sorted(common):
        for name, r in runs.items():
            m = ag.measures(next(lp for lp in r.loops if lp.name == test))
            c = m.cycles
            print(f"| {test} | {name} | {m.strength:.4f} ({m.at_strength:.3f}) | "
                  + ", ".join(f"{x.slope:.3f}" for x in c) + " | " + ", ".join(f"{x.peak:.4f}" for x in c) + " | "
                  + ", ".join(f"{x.at_return:.4f}" for x in c) + " | "
                  + ", ".join(str(x.contacts_at_return) for x in c) + " |")


if __name__ == "__main__":
    main(sys.argv[1:])
