#!/bin/bash
# Slurm batch script for an emaref sweep on a cluster (README "Sweeps").
# Every task is one MPI rank and computes points (rank 0 too); points are
# handed out one at a time, so ranks never idle while work remains.  If the
# job is killed (time limit, preemption), resubmit it: --resume skips every
# point already in DIR/sweep.journal.
#
#   sbatch scripts/reports/sweep.sbatch                 (edit the grid below first)
#
#SBATCH --job-name=emaref-sweep
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=1
#SBATCH --time=02:00:00
#SBATCH --output=emaref-sweep-%j.log
#SBATCH --requeue
set -euo pipefail
EMAREF=${EMAREF:-emaref}
OUT=${OUT:-sweep-speed-width}
# srun starts the ranks through Slurm's PMI; `mpirun "$EMAREF" ...` works as well
srun "$EMAREF" sweep --quiet --resume \
	--grid operation.speed_rpm=60:600:55 \
	--grid spall.width=0.00025:0.0025:46 \
	--out "$OUT"
