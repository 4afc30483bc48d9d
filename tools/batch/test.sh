#!/usr/bin/env bash
# CI's check of the batch rendering flow (tools/batch_local.sh, tools/batch/task.sh and merge.sh,
# the Slurm scripts with a stand-in sbatch, the Kubernetes manifests' commands run locally), on
# the bundled Cornell box at 64×64: 3 tasks of 16 spp against single renders of 48 spp.
#
#   tools/batch/test.sh        (from the project root, after cargo build --release -p plt)
#
# The merged image must agree with a single 48 spp render within noise: relMSE(merged, single)
# ≤ 1.5 × relMSE(single', single), single' a second 48 spp render of another seed (the noise of
# two images of that sample count, measured in the same run), and |mean ratio − 1| ≤ 1 %.
# Measured over 6 seed sets: relMSE(merged, single) 0.00268–0.00287 and relMSE(single', single)
# 0.00250–0.00272 (ratio 0.99–1.15), mean ratios within 0.35 %; one task's 16 spp image against
# the single render gives 0.0054–0.0058 (2.1×) and is rejected, as the check shows. All seeds
# are fixed, so the result is deterministic. The structural failures (a missing task, a task of
# another sample count, a foreign output) must fail loudly.
set -euo pipefail
cd "$(dirname "$0")/../.."
plt=${PLT:-$PWD/target/release/plt}
export PLT=$plt
scene=mitsuba_scenes/cornell-box/cornell-box.xml
args=(-D res=64)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
passed=0; failed=0
ok() { echo "  ok   $*"; passed=$((passed + 1)); }
bad() { echo "  FAIL $*"; failed=$((failed + 1)); }
check() { local what=$1; shift; if "$@" >"$tmp/out" 2>&1; then ok "$what"; else bad "$what"; sed 's/^/       /' "$tmp/out"; fi; }
fails() { # fails WHAT PATTERN cmd...: the command must exit non-zero and print PATTERN
  local what=$1 pat=$2; shift 2
  if "$@" >"$tmp/out" 2>&1; then bad "$what (it succeeded)"; sed 's/^/       /' "$tmp/out"
  elif grep -q -- "$pat" "$tmp/out"; then ok "$what: $(grep -m1 -- "$pat" "$tmp/out" | cut -c1-150)"
  else bad "$what (no '$pat' in its output)"; sed 's/^/       /' "$tmp/out"; fi
}
field() { sed -n "s/.*\\b$1=\\([^ ]*\\).*/\\1/p" <<<"$2"; }
same_image() { # bit-identical sums and the same samples
  [ "$("$plt" info "$1")" = "$("$plt" info "$2")" ] && "$plt" compare "$1" "$2" --max-relmse 0 >/dev/null &&
    "$plt" compare "$1" "$2" | grep -q 'rmse=0.000000 '
}
start=$SECONDS

echo "== batch: tools/batch_local.sh 3 (seeds 100-102, 16 spp each)"
b=$tmp/batch
check "batch_local.sh 3 renders and merges" tools/batch_local.sh 3 "$scene" 100 16 "$b" "${args[@]}"
info=$("$plt" info "$b/merged.exr")
check "merged.exr holds 48 spp of seeds 100,101,102 ($info)" \
  test "$(field spp "$info") $(field seeds "$info")" = "48 100,101,102"
sums_before=$(cksum "$b"/task-*.exr)
check "a second run renders nothing (every task complete)" tools/batch_local.sh 3 "$scene" 100 16 "$b" "${args[@]}"
check "... and leaves the task outputs untouched" test "$(cksum "$b"/task-*.exr)" = "$sums_before"
check "... every task said complete" test "$(grep -l 'complete' "$b"/task-*.log | wc -l)" = 3

echo "== within noise of one render of the summed spp"
"$plt" render "$scene" "${args[@]}" --spp 48 --seed 1000 -q -o "$tmp/single.exr" 2>/dev/null
"$plt" render "$scene" "${args[@]}" --spp 48 --seed 2000 -q -o "$tmp/single2.exr" 2>/dev/null
noise=$(field relmse "$("$plt" compare "$tmp/single2.exr" "$tmp/single.exr")")
tol=$(awk -v n="$noise" 'BEGIN { printf "%.6f", 1.5 * n }')
line=$("$plt" compare "$b/merged.exr" "$tmp/single.exr")
echo "  merged vs single: $line (noise of two 48 spp renders $noise, tolerance $tol)"
check "relMSE(merged, single) <= 1.5 x noise" "$plt" compare "$b/merged.exr" "$tmp/single.exr" --max-relmse "$tol"
check "|mean ratio - 1| <= 1 %" awk -v m="$(field mean_ratio "$line")" 'BEGIN { exit !(m > 0.99 && m < 1.01) }'
fails "the check rejects one task's 16 spp image" "exceeds" \
  "$plt" compare "$b/task-0.exr" "$tmp/single.exr" --max-relmse "$tol"

echo "== restartable tasks"
r=$tmp/resume; mkdir -p "$r"
# task 1 stopped after a few of its 16 spp (a time budget far below its render time, one thread):
# its checkpoint is there, its output is not
"$plt" render "$scene" "${args[@]}" --spp 16 --seed 101 -q --time 0.05 --threads 1 --checkpoint 0 \
  --checkpoint-file "$r/task-1.checkpoint.exr" -o "$tmp/partial.exr" 2>/dev/null
echo "  interrupted task 1: $("$plt" info "$r/task-1.checkpoint.exr")"
check "an interrupted task resumes its checkpoint" tools/batch/task.sh "$scene" 1 100 16 "$r" "${args[@]}"
cp "$tmp/out" "$tmp/resumed.log"
check "... it said so" grep -q "resuming from .* of 16 spp" "$tmp/resumed.log"
check "... bit-identical to the uninterrupted task" same_image "$r/task-1.exr" "$b/task-1.exr"
check "... and removed its checkpoint" test ! -e "$r/task-1.checkpoint.exr"
# task 2 killed after its last checkpoint and before its output
"$plt" render "$scene" "${args[@]}" --spp 16 --seed 102 -q --checkpoint 0 \
  --checkpoint-file "$r/task-2.checkpoint.exr" -o "$tmp/partial.exr" 2>/dev/null
check "a complete checkpoint becomes the output" tools/batch/task.sh "$scene" 2 100 16 "$r" "${args[@]}"
check "... bit-identical to the uninterrupted task" same_image "$r/task-2.exr" "$b/task-2.exr"
fails "another batch's output is refused, not overwritten" "not this task's output" \
  tools/batch/task.sh "$scene" 1 100 8 "$r" "${args[@]}"
fails "another seed's checkpoint is refused" "not this task's checkpoint" \
  bash -c "cp '$b/task-0.exr' '$r/task-0.checkpoint.exr' && tools/batch/task.sh '$scene' 0 200 16 '$r' ${args[*]}"
rm -f "$r/task-0.checkpoint.exr"
fails "a checkpoint of other settings is refused by plt" "other settings" \
  bash -c "'$plt' render '$scene' -D res=32 --spp 2 --seed 100 -q --checkpoint 0 --checkpoint-file '$r/task-0.checkpoint.exr' -o '$tmp/p.exr' 2>/dev/null && tools/batch/task.sh '$scene' 0 100 16 '$r' ${args[*]}"
rm -f "$r/task-0.checkpoint.exr"

echo "== the merge step fails loudly"
m=$tmp/missing; mkdir -p "$m"; cp "$b/task-0.exr" "$b/task-2.exr" "$m/"
fails "a missing task" "(tasks 1)" tools/batch/merge.sh "$m" 3 16
check "... and writes nothing" test ! -e "$m/merged.exr"
"$plt" render "$scene" "${args[@]}" --spp 8 --seed 101 -q -o "$m/task-1.exr" 2>/dev/null
fails "a task of another sample count" "holds 8 spp, not the 16" tools/batch/merge.sh "$m" 3 16
cp "$b/task-0.exr" "$m/task-1.exr"
fails "a repeated seed" "seed 100" tools/batch/merge.sh "$m" 3 16

echo "== Slurm: tools/slurm/submit.sh with a stand-in sbatch, then the job scripts as Slurm runs them"
mkdir -p "$tmp/bin"
cat >"$tmp/bin/sbatch" <<'SB'
#!/usr/bin/env bash
n=$(( $(wc -l <"$SBATCH_LOG" 2>/dev/null || echo 0) + 41 ))
{ printf '%s' "$n"; printf ' %q' "$@"; echo; } >>"$SBATCH_LOG"
env | grep -E '^(BATCH_|PLT)' | sort >"$SBATCH_LOG.env$n"
echo "$n"
SB
chmod +x "$tmp/bin/sbatch"
s=$tmp/slurm
check "submit.sh submits" env SBATCH="$tmp/bin/sbatch" SBATCH_LOG="$tmp/sbatch.log" \
  tools/slurm/submit.sh "$scene" 3 16 "$s" --base-seed 100 --cpus 2 -- "${args[@]}"
check "... an array 0-2 of render_array.sbatch" grep -q -- "^41 .*--array=0-2 .*render_array.sbatch$" "$tmp/sbatch.log"
check "... and merge.sbatch after it (afterok:41)" grep -q -- "^42 .*--dependency=afterok:41 .*merge.sbatch$" "$tmp/sbatch.log"
set -a
# shellcheck disable=SC1090
. <(sed 's/=\(.*\)/="\1"/' "$tmp/sbatch.log.env41")
set +a
for i in 0 1 2; do
  SLURM_ARRAY_TASK_ID=$i SLURM_CPUS_PER_TASK=2 bash tools/slurm/render_array.sbatch >>"$tmp/slurm.log" 2>&1 ||
    bad "render_array.sbatch task $i"
done
check "merge.sbatch merges" bash tools/slurm/merge.sbatch
check "... the image of tools/batch_local.sh, bit for bit" same_image "$s/merged.exr" "$b/merged.exr"
unset BATCH_SCENE BATCH_OUT BATCH_SPP BATCH_BASE_SEED BATCH_TASKS BATCH_ARGS PLT_TOOLS
export PLT=$plt

echo "== Kubernetes: the manifests' commands, run locally with /data on a folder"
if python3 -c 'import yaml' 2>/dev/null; then
  d=$tmp/data; mkdir -p "$d/plt/bin" "$d/out"
  ln -s "$plt" "$d/plt/bin/plt"; ln -s "$PWD/tools" "$d/plt/tools"; ln -s "$PWD/mitsuba_scenes/cornell-box" "$d/scene"
  python3 - "$d" >"$tmp/k8s.sh" <<'PY'
import shlex, sys, yaml
data = sys.argv[1]
docs = {}
for f in ("pvc.yaml", "render-job.yaml", "merge-job.yaml"):
    for doc in yaml.safe_load_all(open("tools/k8s/" + f)):
        docs[(doc["kind"], doc["metadata"]["name"])] = doc
assert ("PersistentVolumeClaim", "plt-data") in docs
render, merge = docs[("Job", "plt-render")], docs[("Job", "plt-merge")]
assert render["spec"]["completionMode"] == "Indexed", "the render Job must be Indexed"
def container(job, overrides):
    spec = job["spec"]["template"]["spec"]
    vols = {v["name"]: v["persistentVolumeClaim"]["claimName"] for v in spec["volumes"]}
    c = spec["containers"][0]
    assert all(vols[m["name"]] == "plt-data" and m["mountPath"] == "/data" for m in c["volumeMounts"])
    env = {e["name"]: overrides.get(e["name"], e["value"]).replace("/data", data) for e in c["env"]}
    cmd = [x.replace("/data", data) for x in c["command"]]
    return " ".join("%s=%s" % (k, shlex.quote(v)) for k, v in env.items()) + " " + " ".join(map(shlex.quote, cmd))
tasks = render["spec"]["completions"]
menv = {e["name"]: e["value"] for e in merge["spec"]["template"]["spec"]["containers"][0]["env"]}
renv = {e["name"]: e["value"] for e in render["spec"]["template"]["spec"]["containers"][0]["env"]}
assert int(menv["TASKS"]) == tasks and menv["SPP"] == renv["SPP"], "merge-job.yaml's TASKS/SPP differ from render-job.yaml"
small = {"SPP": "16", "BASE_SEED": "100", "RENDER_ARGS": "-D res=64", "TASKS": "3"}
for i in range(3):
    print("JOB_COMPLETION_INDEX=%d %s || exit 1" % (i, container(render, small)))
print(container(merge, small))
PY
  check "the render Job's command for indices 0-2, then the merge Job's" bash "$tmp/k8s.sh"
  check "... the image of tools/batch_local.sh, bit for bit" same_image "$d/out/merged.exr" "$b/merged.exr"
else
  echo "  skipped: no Python yaml module (pip install pyyaml) to read the manifests"
fi

echo "batch checks took $((SECONDS - start)) s"
echo "batch: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
