#!/usr/bin/env bash
# pair_style mesocontact (bindings/lammps) against LAMMPS's own granular styles, same session
# (not a test).
#   tests/bench/bench_pair_style.sh [STEPS=5000] [REPS=3] [WORKDIR=/tmp/mesocontact-lammps]
# On the settled 1e4 packing of tests/bench/lammps (settled once by in.settle, about 3 min per mu;
# bench_bulk_vs_lammps.sh shares them): gran/hooke/history, pair granular and pair mesocontact
# with fix wall/mesocontact (its vector pass, and its scalar kernel as mesocontact-scalar), mu 0.01
# and 0.5, 1 and 2 MPI ranks, interleaved REPS times; prints the median particle-steps/s of each
# and its ratio to gran/hooke/history on the same ranks.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
steps=${1:-5000}; reps=${2:-3}; work=${3:-/tmp/mesocontact-lammps}
inc="$root/build/lammps/mesocontact.lmp"
[ -f "$inc" ] || { echo "no $inc: build the pair style first (bindings/lammps/README.md)" >&2; exit 1; }
mkdir -p "$work" && cp -f "$root"/tests/bench/lammps/* "$work"/ && chmod u+w "$work"/*
cd "$work"
for mu in 0.01 0.5; do
  [ -f settled_mu$mu.data ] || lmp -in in.settle -var mu $mu -var model hooke -log settle_$mu.log -screen none
done
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
out=pair_style_results.txt; : > $out
rate() {  # model mu ranks -> particle-steps/s of the timed run (mesocontact-scalar: the pair
  # style with its vector pass off, MESOCONTACT_SIMD=off)
  local log=style_$1_$2_$3.log model=$1 simd=auto
  [ "$model" = mesocontact-scalar ] && model=mesocontact simd=off
  MESOCONTACT_SIMD=$simd mpirun -np $3 -x MESOCONTACT_SIMD lmp -in in.bench -var model $model -var mu $2 \
    -var steps $steps -var mesocontact_lmp "$inc" -log $log -screen none
  grep "^Loop time of" $log | tail -1 | awk '{print $(NF-1)*$9/$4}'
}
for rep in $(seq 1 $reps); do
  for mu in 0.01 0.5; do
    for n in 1 2; do
      for model in hooke granular mesocontact mesocontact-scalar; do echo "$model $mu $n $(rate $model $mu $n)" >> $out; done
    done
  done
done
python3 - "$out" <<'PY'
import sys, statistics as st, collections
rows = collections.defaultdict(list)
for line in open(sys.argv[1]):
    m, mu, n, r = line.split()
    rows[(m, mu, n)].append(float(r))
print(f"{'model':18s} {'mu':>5s} {'ranks':>5s} {'particle-steps/s':>17s} {'/ hooke':>8s}  (median of {len(next(iter(rows.values())))})")
for (m, mu, n), r in sorted(rows.items(), key=lambda kv: (kv[0][1], kv[0][2], kv[0][0])):
    base = st.median(rows[("hooke", mu, n)])
    print(f"{m:18s} {mu:>5s} {n:>5s} {st.median(r):17.4g} {st.median(r) / base:8.3f}")
PY
