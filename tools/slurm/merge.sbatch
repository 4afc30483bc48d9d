#!/usr/bin/env bash
# The merge job of a batch render (submitted by tools/slurm/submit.sh with
# --dependency=afterok on the array): tools/batch/merge.sh BATCH_OUT BATCH_TASKS BATCH_SPP.
#SBATCH --job-name=plt-merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
set -euo pipefail
: "${PLT_TOOLS:?PLT_TOOLS (the tools folder) is not set: submit with tools/slurm/submit.sh}"
exec "$PLT_TOOLS/batch/merge.sh" "$BATCH_OUT" "$BATCH_TASKS" "$BATCH_SPP"
