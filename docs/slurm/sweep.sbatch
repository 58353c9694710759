#!/bin/bash
#SBATCH --job-name=hmcvt-sweep
#SBATCH --array=0-15
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=logs/%x-%A_%a.out
set -euo pipefail
# One shard per array task: `--shard slurm` takes the shard from
# SLURM_ARRAY_TASK_ID and the shard count from the array's size, so --array
# alone decides both. Number the tasks from 0. A rerun of some tasks
# (--array=3,7) keeps the count of the shard files already in SWEEP_OUT.
srun hmcvt sweep "${SWEEP:-designs/sweeps/bench-10k.json}" --shard slurm \
  --out "${SWEEP_OUT:?set SWEEP_OUT to a directory that every node sees}" \
  --jobs "$SLURM_CPUS_PER_TASK"
