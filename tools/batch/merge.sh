#!/usr/bin/env bash
# The merge step of a batch render: checks that all TASKS outputs OUTDIR/task-0.exr …
# task-(TASKS-1).exr exist and hold SPP spp each, and adds them with `plt merge` into OUT
# (default OUTDIR/merged.exr), the image of one render of TASKS × SPP spp.
#
#   tools/batch/merge.sh OUTDIR TASKS SPP [OUT]
#
# Fails loudly, naming the tasks or files, when a task's output is missing (a failed or unfinished
# task: a checkpoint is never merged), holds another sample count, or repeats a seed, or when the
# renders differ in scene or settings. Rerunning it is safe (OUT is written atomically).
# Environment: PLT, as for task.sh.
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,11p' "$0" >&2
  exit 2
fi
outdir=$1; tasks=$2; spp=$3; out=${4:-$outdir/merged.exr}
case $tasks$spp in '' | *[!0-9]*) echo "merge.sh: TASKS and SPP must be positive integers" >&2; exit 2;; esac
[ "$tasks" -ge 1 ] || { echo "merge.sh: TASKS must be at least 1" >&2; exit 2; }
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
plt=${PLT:-}
if [ -z "$plt" ]; then
  if [ -x "$root/target/release/plt" ]; then plt=$root/target/release/plt; else plt=plt; fi
fi
inputs=(); missing=()
for ((i = 0; i < tasks; i++)); do
  f=$outdir/task-$i.exr
  if [ -f "$f" ]; then inputs+=("$f"); else missing+=("$i"); fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "merge.sh: ${#missing[@]} of $tasks tasks have no output in $outdir (tasks ${missing[*]}); rerun them (a rerun resumes from its checkpoint)" >&2
  exit 1
fi
if [ "$tasks" -eq 1 ]; then
  info=$("$plt" info "${inputs[0]}")
  [ "$(sed -n 's/.*spp=\([0-9]*\).*/\1/p' <<<"$info")" = "$spp" ] ||
    { echo "merge.sh: ${inputs[0]} does not hold $spp spp ($info)" >&2; exit 1; }
  cp "${inputs[0]}" "$out.tmp.$$"
  mv "$out.tmp.$$" "$out"
else
  "$plt" merge --expect-spp "$spp" "${inputs[@]}" -o "$out"
fi
echo "merge.sh: $out holds $tasks tasks × $spp spp: $("$plt" info "$out")"
