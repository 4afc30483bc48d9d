#!/usr/bin/env bash
# One task of a Slurm job array of a batch render (submitted by tools/slurm/submit.sh, which
# exports BATCH_SCENE, BATCH_SPP, BATCH_BASE_SEED, BATCH_OUT, BATCH_ARGS, PLT and PLT_TOOLS):
# task SLURM_ARRAY_TASK_ID runs tools/batch/task.sh, i.e. seed BATCH_BASE_SEED + index into
# BATCH_OUT/task-INDEX.exr, resuming its checkpoint after a preemption or requeue.
#SBATCH --job-name=plt-render
#SBATCH --cpus-per-task=16
#SBATCH --time=12:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?not an array task: submit with tools/slurm/submit.sh}"
: "${PLT_TOOLS:?PLT_TOOLS (the tools folder) is not set: submit with tools/slurm/submit.sh}"
# BATCH_ARGS: plt render options, split at white space (-D name=value ...)
read -r -a extra <<<"${BATCH_ARGS:-}"
exec "$PLT_TOOLS/batch/task.sh" "$BATCH_SCENE" "$SLURM_ARRAY_TASK_ID" "$BATCH_BASE_SEED" \
  "$BATCH_SPP" "$BATCH_OUT" "${extra[@]}" --threads "${SLURM_CPUS_PER_TASK:-0}"
