#!/bin/bash
# A gvdeploy sweep as a Slurm job array: each array task runs one shard of the sweep (gvdeploy
# reads SLURM_ARRAY_TASK_ID and SLURM_ARRAY_TASK_COUNT) into $OUT/shard-I-of-M; merge them after
# with `gvdeploy sweep merge $OUT/shard-* --out $OUT/merged` (docs/clusters.md). Exit code 3 of a
# task: a run of its shard was unsafe (its rows and runs/seed-S.toml are written all the same).
#SBATCH --job-name=gvdeploy-sweep
#SBATCH --array=0-3
#SBATCH --cpus-per-task=1
#SBATCH --output=sweep-%A_%a.log
set -euo pipefail
gvdeploy sweep "${SCENARIO:-examples/paper.toml}" --runs "${RUNS:-1000}" --out "${OUT:-campaign}" \
    --jobs "${SLURM_CPUS_PER_TASK:-1}"
