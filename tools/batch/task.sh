#!/usr/bin/env bash
# One task of a batch render: renders SCENE with seed BASE_SEED + INDEX and SPP samples per pixel
# into OUTDIR/task-INDEX.exr, checkpointing to OUTDIR/task-INDEX.checkpoint.exr. The same command
# is every scheduler's task (tools/slurm, tools/k8s, tools/batch_local.sh).
#
#   tools/batch/task.sh SCENE INDEX BASE_SEED SPP OUTDIR [plt render options: -D name=value ...]
#
# Idempotent and restartable, so a scheduler may run it again after a preemption, a node failure
# or a resubmission of the whole array:
#   - its output exists and holds SPP spp of its seed: prints "complete" and exits 0 at once;
#   - its checkpoint exists: continues it (`plt render --resume`, bit-identical to an uninterrupted
#     render); a checkpoint that already holds SPP spp (killed between the last checkpoint and the
#     output) becomes the output;
#   - an output or checkpoint of another seed or sample count (another batch in the same OUTDIR)
#     is an error naming it: nothing is overwritten.
# plt writes every image to a temporary file and renames it, so a killed task never leaves a
# partial output or checkpoint. A different scene or -D value than the checkpoint's is refused by
# plt (it names the difference).
#
# Environment: PLT (the plt binary; default target/release/plt of this checkout, else plt on
# PATH), CHECKPOINT_SECONDS (default 300: how much a killed task loses at most).
set -euo pipefail
if [ $# -lt 5 ]; then
  sed -n '2,21p' "$0" >&2
  exit 2
fi
scene=$1; index=$2; base=$3; spp=$4; outdir=$5; shift 5
for v in "$index" "$base" "$spp"; do
  case $v in '' | *[!0-9]*) echo "task.sh: INDEX, BASE_SEED and SPP must be non-negative integers, got '$v'" >&2; exit 2;; esac
done
[ "$spp" -gt 0 ] || { echo "task.sh: SPP must be at least 1" >&2; exit 2; }
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
plt=${PLT:-}
if [ -z "$plt" ]; then
  if [ -x "$root/target/release/plt" ]; then plt=$root/target/release/plt; else plt=plt; fi
fi
seed=$((base + index))
mkdir -p "$outdir"
out=$outdir/task-$index.exr
ckpt=$outdir/task-$index.checkpoint.exr
say() { echo "task $index (seed $seed): $*" >&2; }

# field NAME "spp=… seeds=… size=… settings=…" → the value
field() { sed -n "s/.*\\b$1=\\([^ ]*\\).*/\\1/p" <<<"$2"; }

if [ -f "$out" ]; then
  info=$("$plt" info "$out") || { say "cannot read its output $out; remove it to render again"; exit 1; }
  if [ "$(field spp "$info")" = "$spp" ] && [ "$(field seeds "$info")" = "$seed" ]; then
    rm -f "$ckpt"
    say "complete ($out: $info)"
    exit 0
  fi
  say "$out is not this task's output ($info, expected spp=$spp seeds=$seed): another batch's? Remove it or use another OUTDIR"
  exit 1
fi

resume=()
if [ -f "$ckpt" ]; then
  info=$("$plt" info "$ckpt") || { say "cannot read its checkpoint $ckpt; remove it to start over"; exit 1; }
  have=$(field spp "$info")
  if [ "$(field seeds "$info")" != "$seed" ] || [ "$have" -gt "$spp" ]; then
    say "$ckpt is not this task's checkpoint ($info, expected seeds=$seed and at most spp=$spp): another batch's? Remove it or use another OUTDIR"
    exit 1
  fi
  if [ "$have" -eq "$spp" ]; then
    # killed after the last checkpoint and before the output: the checkpoint is the output
    cp "$ckpt" "$out.tmp.$$"
    mv "$out.tmp.$$" "$out"
    rm -f "$ckpt"
    say "complete (its checkpoint held all $spp spp; now $out)"
    exit 0
  fi
  say "resuming from $ckpt ($have of $spp spp)"
  resume=(--resume "$ckpt")
else
  say "rendering $scene, $spp spp"
fi
"$plt" render "$scene" "$@" --spp "$spp" --seed "$seed" --quiet \
  --checkpoint "${CHECKPOINT_SECONDS:-300}" --checkpoint-file "$ckpt" "${resume[@]}" -o "$out"
rm -f "$ckpt"
say "done ($out)"
