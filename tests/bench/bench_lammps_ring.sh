#!/usr/bin/env bash
# pair_style mesocontact on an exported ring in a steady shear (not a test): the vector pair pass
# against the scalar kernel (MESOCONTACT_SIMD=off), 1 and 2 MPI ranks, interleaved REPS times.
#   tests/bench/bench_lammps_ring.sh RING [STEPS=4000] [REPS=3] [WORKDIR=/tmp/mesocontact-ring-bench]
# RING: a folder of `mesocontact export-lammps` that LAMMPS has run (its dump.atoms): the run
# restarts from its last frame (a sheared state; the exported filling may still be settling) with
# the exported deck, dumps removed (its computes kept), for STEPS steps. Prints the median
# particle-steps/s of each.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
ring=$(cd "$1" && pwd); steps=${2:-4000}; reps=${3:-3}; work=${4:-/tmp/mesocontact-ring-bench}
mkdir -p "$work"
PYTHONPATH="$root/build/python" /usr/bin/python3 - "$ring" "$work/sheared.data" <<'PY'
import sys
import numpy as np
from mesocontact import lammps
ring, out = sys.argv[1], sys.argv[2]
fr = lammps.read_dump(f"{ring}/dump.atoms")[-1]
box = [(float(w[0]), float(w[1])) for w in (ln.split() for ln in open(f"{ring}/data.lammps"))
       if len(w) == 4 and w[2].endswith("lo")]
density = fr["mass"] / (4.0 / 3.0 * np.pi * fr["radius"] ** 3)
lammps.write_data(out, fr.vectors("x", "y", "z"), fr["radius"], density, velocities=fr.vectors("vx", "vy", "vz"),
                  spins=fr.vectors("omegax", "omegay", "omegaz"), types=fr["type"].astype(int), box=tuple(box), ntypes=3)
print(f"from step {fr.step} of {ring}/dump.atoms: {len(fr['x'])} atoms")
PY
grep -v -e "^dump" "$ring/in.lammps" | sed -e "s/^run .*/run $steps/" -e "s#^read_data .*#read_data sheared.data#" > "$work/in.bench"
cd "$work"
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=ring_results.txt; : > $out
for rep in $(seq 1 $reps); do
  for n in 1 2; do
    for simd in auto off; do
      MESOCONTACT_SIMD=$simd mpirun -np $n -x MESOCONTACT_SIMD lmp -in in.bench -log ring_${simd}_$n.log -screen none
      echo "$simd $n $(grep '^Loop time of' ring_${simd}_$n.log | tail -1 | awk '{print $(NF-1)*$9/$4}')" >> $out
    done
  done
done
python3 - "$out" <<'PY'
import sys, statistics as st, collections
rows = collections.defaultdict(list)
for line in open(sys.argv[1]):
    simd, n, r = line.split()
    rows[(simd, n)].append(float(r))
for n in ("1", "2"):
    v, s = st.median(rows[("auto", n)]), st.median(rows[("off", n)])
    print(f"{n} rank(s): vector pass {v:.4g}, scalar kernel {s:.4g} particle-steps/s, vector/scalar {v / s:.3f}")
PY
