"""Thread scaling and contention of the bulk engine on a ring-shear checkpoint (not a test).

    PYTHONPATH=build/python /usr/bin/python3 tests/bench/bench_threads.py CHECKPOINT \
        [--threads 1,2] [--steps 3000] [--reps 3] [--busy 0,1] [--wait-policy default,passive] \
        [--builds build/python,OTHER/python]

CHECKPOINT: e.g. the `thesis` preset's settled filling (`build/mesocontact ringshear --preset
thesis --time 0.015 --out DIR --no-vtk` writes DIR/checkpoint.bin after the 1 s of settling).
Each measurement is its own process: it loads the checkpoint on THREADS threads, steps 200 steps
to warm up, then STEPS timed ones, and prints mobile particle-steps per second. The measurements
are interleaved over REPS rounds (every build x wait policy x busy x threads in each round), and
the medians printed with the ratio to 1 thread of the same build, policy and load.
--busy K runs K single-threaded busy loops beside each measurement (another user's processes on
the machine: the contention of issue 21); --wait-policy sets OMP_WAIT_POLICY for the run
(default: unset, libgomp spins a while at a barrier, then sleeps).
"""
import argparse
import collections
import os
import statistics
import subprocess
import sys
import time


def one(checkpoint, threads, steps):
    import numpy as np
    from mesocontact import bulk
    sim = bulk.Simulation.load(checkpoint, threads=threads)
    mobile = int(np.count_nonzero(np.asarray(sim.kinds) == 0))  # 0: mobile (the glued ones do not count)
    sim.step(200)
    t0 = time.perf_counter()
    sim.step(steps)
    wall = time.perf_counter() - t0
    print(f"{mobile * steps / wall:.4e} {sim.pair_kernel}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("checkpoint")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--steps", type=int, default=3000)
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--busy", default="0")
    ap.add_argument("--wait-policy", default="default")
    ap.add_argument("--builds", default=os.environ.get("PYTHONPATH", "build/python"))
    ap.add_argument("--one", action="store_true", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.one:
        one(a.checkpoint, int(a.threads), a.steps)
        return
    threads = [int(t) for t in a.threads.split(",")]
    busy = [int(b) for b in a.busy.split(",")]
    policies = a.wait_policy.split(",")
    builds = a.builds.split(",")
    rates = collections.defaultdict(list)
    for rep in range(a.reps):
        for build in builds:
            for policy in policies:
                for k in busy:
                    for th in threads:
                        env = dict(os.environ, PYTHONPATH=build)
                        env.pop("OMP_WAIT_POLICY", None)
                        if policy != "default":
                            env["OMP_WAIT_POLICY"] = policy
                        hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(k)]
                        try:
                            out = subprocess.run([sys.executable, __file__, a.checkpoint, "--one", "--threads", str(th),
                                                  "--steps", str(a.steps)], env=env, check=True, capture_output=True,
                                                 text=True).stdout.split()
                        finally:
                            for h in hogs:
                                h.kill()
                                h.wait()
                        rates[(build, policy, k, th)].append(float(out[0]))
                        print(f"round {rep + 1}: {build} policy={policy} busy={k} threads={th} "
                              f"{float(out[0]):.3e} mobile particle-steps/s ({out[1]})", flush=True)
    print("medians (mobile particle-steps/s; x: over 1 thread of the same build, policy and load):")
    for (build, policy, k, th), r in sorted(rates.items()):
        base = rates.get((build, policy, k, 1))
        ratio = f"  x{statistics.median(r) / statistics.median(base):.2f}" if base else ""
        print(f"  {build} policy={policy} busy={k} threads={th}: {statistics.median(r):.3e} "
              f"({len(r)} rounds: {', '.join(f'{x:.2e}' for x in r)}){ratio}")


if __name__ == "__main__":
    main()
