#!/usr/bin/env bash
# Side-by-side throughput of the smear SDEM engine and LAMMPS on the same settled packing
# (bench/sdem_throughput_bench prepares it and exports a LAMMPS data file).
#
# LAMMPS: dimension 2, atom_style sphere, pair_style gran/hooke/history (same kn, kt = kn/2,
# no dashpot), fix nve/sphere, fix enforce2d, gravity, wall/gran planes where our walls are,
# the same dt, number of steps and neighbour skin, CORES MPI ranks. Ours: the same discs,
# CORES OpenMP threads, with the Mohr-Coulomb regulation on (the engine as SDEM uses it) and
# off (the plain DEM that LAMMPS runs). Prints `ratio: X` last (ours, regulation on, over LAMMPS).
#
# usage: bench/sdem_vs_lammps.sh [BUILD_DIR]   env: N (100000), STEPS (500), CORES (2),
#        WORK_DIR (keep/reuse the prepared packing there)
# On a machine shared with other jobs both sides are told to yield while waiting
# (OMP_WAIT_POLICY=passive for ours, mpi_yield_when_idle for OpenMPI): spinning threads
# that lose their core to another process make every barrier cost a time slice.
set -euo pipefail
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
BUILD=${1:-build}
N=${N:-100000}
STEPS=${STEPS:-500}
CORES=${CORES:-2}
if ! command -v lmp > /dev/null; then
  echo "installing Debian's lammps ..." >&2
  apt-get install -y lammps > /dev/null
fi
if [ -n "${WORK_DIR:-}" ]; then
  WORK=$WORK_DIR
  mkdir -p "$WORK"
else
  WORK=$(mktemp -d)
  trap 'rm -rf "$WORK"' EXIT
fi
if [ -f "$WORK/packing.ckpt" ]; then
  SOURCE=(--load "$WORK/packing.ckpt")
else
  SOURCE=(--particles "$N" --save "$WORK/packing.ckpt")
fi
"$BUILD/bench/sdem_throughput_bench" "${SOURCE[@]}" --steps "$STEPS" --repeat 1 \
  --lammps-data "$WORK/packing.data" | tee "$WORK/ours.txt"
DT=$(awk '$1 == "on" || $1 == "off" {print $4; exit}' "$WORK/ours.txt")
OURS_ON=$(awk -v c="$CORES" '$1 == "on" && $2 == c {print $3}' "$WORK/ours.txt")
OURS_OFF=$(awk -v c="$CORES" '$1 == "off" && $2 == c {print $3}' "$WORK/ours.txt")
read -r XHI YHI < <(awk '/xlo xhi/ {x=$2} /ylo yhi/ {y=$2} END {print x, y}' "$WORK/packing.data")
KN=1e7
KT=5e6
cat > "$WORK/in.lmp" <<LMP
units si
dimension 2
atom_style sphere
boundary f f p
comm_modify vel yes
read_data $WORK/packing.data
set group all density/disc 2650
neighbor 0.0001 bin
neigh_modify delay 0 every 1 check yes
pair_style gran/hooke/history $KN $KT 0.0 NULL 0.5 0
pair_coeff * *
fix integrate all nve/sphere
fix plane all enforce2d
fix g all gravity 9.81 vector 0 -1 0
fix base all wall/gran hooke/history $KN $KT 0.0 NULL 0.5 0 yplane 0.0 NULL
fix sides all wall/gran hooke/history $KN $KT 0.0 NULL 0.5 0 xplane 0.0 $(awk -v x="$XHI" 'BEGIN {print x - 0.01}')
timestep $DT
thermo $STEPS
run 20
run $STEPS
LMP
echo "LAMMPS: $CORES MPI ranks, $STEPS steps, dt = $DT s" >&2
(cd "$WORK" && mpirun --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1 -np "$CORES" lmp -in in.lmp -log none -screen lammps.out) || {
  echo "LAMMPS failed; its output:" >&2; tail -20 "$WORK/lammps.out" >&2; exit 1; }
# "Loop time of T on P procs for S steps with N atoms" (the last run)
LOOP=$(awk '/^Loop time of/ {t=$4} END {print t}' "$WORK/lammps.out")
ATOMS=$(awk '/^Loop time of/ {n=$(NF-1)} END {print n}' "$WORK/lammps.out")
LAMMPS_RATE=$(awk -v t="$LOOP" -v n="$ATOMS" -v s="$STEPS" 'BEGIN {printf "%.4g", n * s / t}')
echo "lammps: $ATOMS atoms, $STEPS steps in $LOOP s: $LAMMPS_RATE particle-steps/s"
echo "smear (regulation off, $CORES threads): $OURS_OFF particle-steps/s"
echo "smear (regulation on, $CORES threads): $OURS_ON particle-steps/s"
awk -v a="$OURS_OFF" -v b="$LAMMPS_RATE" 'BEGIN {printf "ratio (regulation off): %.2f\n", a / b}'
awk -v a="$OURS_ON" -v b="$LAMMPS_RATE" 'BEGIN {printf "ratio: %.2f\n", a / b}'
