#!/bin/bash
# Slurm array job: the full robustness matrix in N shards, one array task per shard, each in
# the project's matrix container (docker/Dockerfile.matrix, converted for the cluster's
# container runtime, e.g. `apptainer build legwheel-matrix.sif docker-daemon://legwheel-matrix:latest`).
#   sbatch --array=1-8 docker/robustness_slurm.sh /shared/robustness
#   # when all tasks are done:
#   apptainer exec legwheel-matrix.sif /opt/legwheel/scripts/robustness merge \
#     --out /shared/robustness/table /shared/robustness/shards/*
# The number of shards is the array size (SLURM_ARRAY_TASK_COUNT).
#SBATCH --job-name=legwheel-robustness
#SBATCH --cpus-per-task=2
#SBATCH --mem=2G
#SBATCH --time=06:00:00
#SBATCH --output=robustness_%A_%a.log
set -euo pipefail
out=${1:?usage: sbatch --array=1-N robustness_slurm.sh RESULTS_DIR}
sif=${LEGWHEEL_MATRIX_SIF:-legwheel-matrix.sif}
k=${SLURM_ARRAY_TASK_ID:?run through sbatch --array}
n=${SLURM_ARRAY_TASK_COUNT:?run through sbatch --array}
mkdir -p "$out/shards/$k"
exec apptainer exec --bind "$out:$out" "$sif" /opt/legwheel/scripts/robustness run \
  --matrix full --shard "$k/$n" --jobs "${SLURM_CPUS_PER_TASK:-2}" --resume --out "$out/shards/$k"
