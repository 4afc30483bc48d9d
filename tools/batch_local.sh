#!/usr/bin/env bash
# A batch render on this machine: runs the task command of the Slurm and Kubernetes batches
# (tools/batch/task.sh) as N processes at once, then their merge step (tools/batch/merge.sh).
#
#   tools/batch_local.sh N SCENE BASE_SEED SPP OUTDIR [plt render options: -D name=value ...]
#
# Task i renders seed BASE_SEED + i with SPP spp into OUTDIR/task-i.exr (log: OUTDIR/task-i.log);
# OUTDIR/merged.exr is then the image of N × SPP spp. Running it again renders only what is not
# complete (a finished task exits at once, an interrupted one resumes its checkpoint). Exits 1,
# naming the tasks and their logs, when a task fails; then nothing is merged.
# Environment: PLT, CHECKPOINT_SECONDS, as for tools/batch/task.sh.
set -euo pipefail
if [ $# -lt 5 ]; then
  sed -n '2,11p' "$0" >&2
  exit 2
fi
n=$1; scene=$2; base=$3; spp=$4; outdir=$5; shift 5
case $n in '' | *[!0-9]*) echo "batch_local.sh: N must be a positive integer, got '$n'" >&2; exit 2;; esac
[ "$n" -ge 1 ] || { echo "batch_local.sh: N must be at least 1" >&2; exit 2; }
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
mkdir -p "$outdir"
pids=()
for ((i = 0; i < n; i++)); do
  "$here/batch/task.sh" "$scene" "$i" "$base" "$spp" "$outdir" "$@" >>"$outdir/task-$i.log" 2>&1 &
  pids+=($!)
done
failed=()
for ((i = 0; i < n; i++)); do
  wait "${pids[$i]}" || failed+=("$i")
done
for ((i = 0; i < n; i++)); do sed 's/^/  /' "$outdir/task-$i.log" | grep -F "task $i " || true; done
if [ ${#failed[@]} -gt 0 ]; then
  for i in "${failed[@]}"; do
    echo "batch_local.sh: task $i failed; its log $outdir/task-$i.log ends:" >&2
    tail -5 "$outdir/task-$i.log" | sed 's/^/    /' >&2
  done
  exit 1
fi
"$here/batch/merge.sh" "$outdir" "$n" "$spp"
