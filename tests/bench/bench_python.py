"""Python-side benchmark (not a test): restitution curves and the per-call overhead of collide.

    PYTHONPATH=build/python /usr/bin/python3 tests/bench/bench_python.py [repeats]

* a 1000-point restitution curve (fig. 3.7 law, chi in [1e-2, 1e2]) with sweep() on
  2 threads, method "exact" and "cvode" (targets: < 0.05 s and < 0.3 s);
* the overhead of one mesocontact.collide call beyond the C++ cost, measured in the
  same run as t(collide) - t(sweep of N identical collisions on 1 thread)/N (target < 5 us).
Medians of `repeats` runs.
"""
import statistics
import sys
import time

import numpy as np

import mesocontact as mc


def median_time(f, repeats):
    f()
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 7
    law = mc.Luding(k1=1e2, kp=5e2, kc=1e2, phi_f=0.05)
    pair = mc.Pair(radius=1.1e-3, density=2000.0)
    v = np.geomspace(1e-2, 1e2, 1000) * law.v_p(pair)
    print(f"1000-point curve, 2 threads (median of {repeats}):")
    for method, target in (("exact", 0.05), ("cvode", 0.3)):
        t = median_time(lambda: mc.sweep(law, pair, v, threads=2, method=method), repeats)
        t1 = median_time(lambda: mc.sweep(law, pair, v, threads=1, method=method), max(3, repeats // 2))
        print(f"  {method:6s} {t * 1e3:8.2f} ms (1 thread {t1 * 1e3:8.2f} ms, speed-up x{t1 / t:.2f}; target < {target * 1e3:g} ms)")
    print("per-call overhead of collide() beyond the C++ cost:")
    for method, chi in (("exact", 0.3), ("exact", 2.0), ("cvode", 0.3)):
        vi = chi * law.v_p(pair)
        n = 2000 if method == "exact" else 100
        same = np.full(n, vi)
        c_cost = median_time(lambda: mc.sweep(law, pair, same, threads=1, method=method), repeats) / n

        def loop():
            for _ in range(n):
                mc.collide(law, pair, vi, method=method)

        py_cost = median_time(loop, repeats) / n
        print(f"  {method:6s} chi = {chi}: collide {py_cost * 1e6:7.2f} us, C++ {c_cost * 1e6:7.2f} us, "
              f"overhead {(py_cost - c_cost) * 1e6:5.2f} us (target < 5 us)")


if __name__ == "__main__":
    main()
