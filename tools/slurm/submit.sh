#!/usr/bin/env bash
# Submits a batch render to Slurm: a job array of TASKS tasks (task i renders seed BASE_SEED + i
# with SPP spp, tools/slurm/render_array.sbatch) and a merge job that runs when every task has
# succeeded (--dependency=afterok; tools/slurm/merge.sbatch), writing OUTDIR/merged.exr.
#
#   tools/slurm/submit.sh SCENE TASKS SPP OUTDIR [--base-seed B] [--cpus C] [--time HH:MM:SS]
#                         [--partition P] [--sbatch "more sbatch options"] [-- plt render options]
#
# SCENE and OUTDIR must be on a file system every node sees. Resubmitting with the same arguments
# is safe: finished tasks exit at once, interrupted ones resume their checkpoints; a larger TASKS
# adds seeds to the same batch. If a task fails, Slurm cancels the merge job
# (--kill-on-invalid-dep); resubmit after fixing the cause. Logs: OUTDIR/slurm-JOB_TASK.log.
# plt render options are split at white space (no spaces inside a -D value).
# Environment: PLT (default: target/release/plt of this checkout, else plt on PATH), SBATCH (the
# sbatch command, default sbatch).
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n '2,16p' "$0" >&2
  exit 2
fi
scene=$1; tasks=$2; spp=$3; outdir=$4; shift 4
base=0; cpus=16; time=12:00:00; opts=()
while [ $# -gt 0 ]; do
  case $1 in
    --base-seed) base=$2; shift 2;;
    --cpus) cpus=$2; shift 2;;
    --time) time=$2; shift 2;;
    --partition) opts+=(--partition "$2"); shift 2;;
    --sbatch) read -r -a more <<<"$2"; opts+=("${more[@]}"); shift 2;;
    --) shift; break;;
    *) echo "submit.sh: unknown option $1 (plt render options go after --)" >&2; exit 2;;
  esac
done
case $tasks$spp$base in '' | *[!0-9]*) echo "submit.sh: TASKS, SPP and --base-seed must be integers" >&2; exit 2;; esac
[ "$tasks" -ge 1 ] || { echo "submit.sh: TASKS must be at least 1" >&2; exit 2; }
[ -f "$scene" ] || { echo "submit.sh: no scene $scene" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
tools=$(dirname "$here")
plt=${PLT:-}
if [ -z "$plt" ]; then
  if [ -x "$tools/../target/release/plt" ]; then plt=$(cd "$tools/.." && pwd)/target/release/plt
  else plt=$(command -v plt) || { echo "submit.sh: no plt binary: build it or set PLT" >&2; exit 2; }; fi
fi
mkdir -p "$outdir"
export PLT=$plt PLT_TOOLS=$tools
BATCH_SCENE=$(cd "$(dirname "$scene")" && pwd)/$(basename "$scene")
BATCH_OUT=$(cd "$outdir" && pwd)
export BATCH_SCENE BATCH_OUT BATCH_SPP=$spp BATCH_BASE_SEED=$base BATCH_TASKS=$tasks BATCH_ARGS="$*"
sbatch=${SBATCH:-sbatch}
array=$("$sbatch" --parsable --array="0-$((tasks - 1))" --cpus-per-task="$cpus" --time="$time" \
  --output="$BATCH_OUT/slurm-%A_%a.log" "${opts[@]}" "$here/render_array.sbatch")
array=${array%%;*}
merge=$("$sbatch" --parsable --dependency="afterok:$array" --kill-on-invalid-dep=yes \
  --output="$BATCH_OUT/slurm-%j-merge.log" "${opts[@]}" "$here/merge.sbatch")
merge=${merge%%;*}
echo "submitted render array $array (tasks 0-$((tasks - 1)), seeds $base-$((base + tasks - 1)), $spp spp each) and merge job $merge -> $BATCH_OUT/merged.exr"
