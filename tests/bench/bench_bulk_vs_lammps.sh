#!/usr/bin/env bash
# Bulk DEM against LAMMPS on the same problem, same session (not a test).
#   tests/bench/bench_bulk_vs_lammps.sh [STEPS=20000] [REPS=3] [WORKDIR=/tmp/mesocontact-lammps]
# Needs Debian's lammps (and openmpi-bin for 2 ranks) and a build (build/tests/bench_bulk).
# Settles the two packings with tests/bench/lammps/in.settle once (about 3 min each),
# then alternates LAMMPS (gran/hooke/history and pair granular, 1 and 2 MPI ranks) and
# mesocontact (1 and 2 threads; the pair kernel the CPU picks and the scalar one,
# MESOCONTACT_SIMD=off) on the same settled_mu*.data, REPS times, and prints medians and
# ratios; then the Luding and Hertz-Mindlin laws on the mu 0.5 packing (1 thread, both kernels),
# and the cost per particle-step from 1e3 (a 7.6 mm column of the same packing) to 1e6
# particles (10 x 10 tiles).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
steps=${1:-20000}; reps=${2:-3}; work=${3:-/tmp/mesocontact-lammps}
src="$root/tests/bench/lammps"
bench="$root/build/tests/bench_bulk"
mkdir -p "$work" && cp -f "$src"/* "$work"/
chmod u+w "$work"/*
cd "$work"
for mu in 0.01 0.5; do
  [ -f settled_mu$mu.data ] || lmp -in in.settle -var mu $mu -var model hooke -log settle_$mu.log -screen none
done
export OMP_NUM_THREADS=1
out=results.txt; : > $out
rate() {  # mu steps threads [tile crop law] -> mesocontact's particle-steps/s
  "$bench" settled_mu$1.data "$@" | sed 's/.*particle_steps_per_s=\([^ ]*\).*/\1/'
}
"$bench" settled_mu0.5.data 0.5 10 1 | sed 's/.*kernel=\([^ ]*\).*/pair kernel: \1/' >> $out
lammps_rate() {  # model mu ranks -> particle-steps/s of the timed run
  local log=run_$1_$2_$3.log
  if [ "$3" = 1 ]; then lmp -in in.bench -var model $1 -var mu $2 -var steps $steps -log $log -screen none
  else mpirun --allow-run-as-root -np $3 lmp -in in.bench -var model $1 -var mu $2 -var steps $steps -log $log -screen none; fi
  grep "^Loop time of" $log | tail -1 | awk '{print $(NF-1)*$9/$4}'
}
for rep in $(seq 1 $reps); do
  for mu in 0.01 0.5; do
    for n in 1 2; do
      echo "lammps hooke $mu $n $(lammps_rate hooke $mu $n)" >> $out
      echo "lammps granular $mu $n $(lammps_rate granular $mu $n)" >> $out
      echo "mesocontact spring-dashpot $mu $n $(rate $mu $steps $n)" >> $out
      echo "mesocontact spring-dashpot-scalar $mu $n $(MESOCONTACT_SIMD=off rate $mu $steps $n)" >> $out
    done
  done
  for law in luding hertz; do
    echo "mesocontact $law 0.5 1 $(rate 0.5 $steps 1 1 0 $law)" >> $out
    echo "mesocontact $law-scalar 0.5 1 $(MESOCONTACT_SIMD=off rate 0.5 $steps 1 1 0 $law)" >> $out
  done
done
echo "scaling (mu 0.5, 1 thread):" >> $out
for spec in "2000 1 0.0076" "2000 1 0" "1000 2 0" "1000 3 0" "300 5 0" "100 10 0"; do
  set -- $spec
  "$bench" settled_mu0.5.data 0.5 $1 1 $2 $3 >> $out
done
python3 - "$out" <<'PY'
import sys, statistics as st, collections
rows = collections.defaultdict(list)
for line in open(sys.argv[1]):
    f = line.split()
    if len(f) == 5 and f[0] in ("lammps", "mesocontact"):
        rows[tuple(f[:4])].append(float(f[4]))
med = {k: st.median(v) for k, v in rows.items()}
print("median particle-steps/s (%d reps):" % max(len(v) for v in rows.values()))
for k in sorted(med):
    print("  %-12s %-14s mu=%-5s ranks/threads=%s  %.3e" % (k[0], k[1], k[2], k[3], med[k]))
for line in open(sys.argv[1]):
    if line.startswith("pair kernel"):
        print(line.strip())
for mu in ("0.01", "0.5"):
    m1, m2 = med[("mesocontact", "spring-dashpot", mu, "1")], med[("mesocontact", "spring-dashpot", mu, "2")]
    s1 = med[("mesocontact", "spring-dashpot-scalar", mu, "1")]
    h1, h2 = med[("lammps", "hooke", mu, "1")], med[("lammps", "hooke", mu, "2")]
    g1 = med[("lammps", "granular", mu, "1")]
    print(f"mu={mu}: 1 thread / LAMMPS hooke 1 rank = {m1/h1:.2f}, / granular 1 rank = {m1/g1:.2f}; "
          f"2 threads / hooke 2 ranks = {m2/h2:.2f}; 2 threads / 1 thread = {m2/m1:.2f}; "
          f"scalar kernel 1 thread / LAMMPS hooke = {s1/h1:.2f}, vector / scalar = {m1/s1:.2f}")
for law in ("luding", "hertz"):
    v, sc = med[("mesocontact", law, "0.5", "1")], med[("mesocontact", law + "-scalar", "0.5", "1")]
    sd = med[("mesocontact", "spring-dashpot", "0.5", "1")]
    print(f"{law} (mu 0.5, 1 thread): {v:.3e} particle-steps/s ({v/sd:.2f} of the spring-dashpot's), "
          f"vector / scalar = {v/sc:.2f}")
for line in open(sys.argv[1]):
    if line.startswith("mesocontact N="):
        f = dict(x.split("=", 1) for x in line.split()[1:] if "=" in x)
        print(f"  N = {f['N']:>6s}: {f['ns_per_particle_step']} ns per particle-step")
PY
