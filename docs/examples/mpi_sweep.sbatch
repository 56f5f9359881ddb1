#!/bin/bash
# A sweep on MPI ranks under Slurm: one rank per task, SLURM_CPUS_PER_TASK threads in each.
# Copy it, set the #SBATCH lines to your cluster, and submit it from the project's folder:
#   sbatch docs/examples/mpi_sweep.sbatch configs/sweep_gate.yaml learn.seeds=10
# Its arguments are mmrl sweep's (the config, then key=value overrides); the store and report go
# to $OUT (default out/<job id>). Rerunning the same command resumes from the store.
#SBATCH --job-name=mmrl-sweep
#SBATCH --ntasks=64
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
set -euo pipefail
mmrl=${MMRL:-./build/release/mmrl}
threads=${SLURM_CPUS_PER_TASK:-1}
out=${OUT:-out/${SLURM_JOB_ID:-mpi}}
[ $# -ge 1 ] || set -- configs/sweep_gate.yaml
# mpirun takes the ranks from the allocation; each rank is bound to its task's cores.
exec mpirun -np "${SLURM_NTASKS:-1}" --map-by "slot:PE=$threads" --bind-to core \
  "$mmrl" sweep "$@" --threads "$threads" --db "$out/results.db" -o "$out"
