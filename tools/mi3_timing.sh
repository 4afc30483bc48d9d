#!/usr/bin/env bash
# Wall time of plt against Mitsuba 3 (scalar_spectral and llvm_ad_spectral) on the same scenes, at the
# same spp and the scene's own resolution, side by side in one run (issue 14's goals).
#
#   tools/mi3_timing.sh [--spp N] [--rounds R] [--integrator path] [--threads T] SCENE.xml...
#
# Per scene and round the three renders run back to back, so machine load shifts hit all three alike;
# the table keeps each renderer's fastest round. Times:
# - plt: the whole `plt render` process (scene load, BVH build, render, EXR write), as a user waits;
# - Mitsuba 3: `mi.render()` only (mi3_render.py's render_s: for llvm_* this includes the JIT compile of
#   the first render, which a user waits for too); its scene load is printed beside it.
# Mitsuba 3 runs through `../shared/tools/mi3_render.py --compat` (needs PyPI `mitsuba`, numpy, and
# libLLVM >= 16 for llvm_*; MI3 names the script elsewhere). `--threads` sets plt's threads; Mitsuba 3
# uses every core (pass the same machine, nothing else to set).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
plt=${PLT:-$here/target/release/plt}
mi3=${MI3:-$here/../shared/tools/mi3_render.py}
py=${PYTHON:-python3}
spp=64; rounds=2; integ=path; threads=""
scenes=()
while [ $# -gt 0 ]; do
  case $1 in
    --spp) spp=$2; shift 2;;
    --rounds) rounds=$2; shift 2;;
    --integrator) integ=$2; shift 2;;
    --threads) threads=$2; shift 2;;
    -h|--help) sed -n 2,15p "$0"; exit 0;;
    *) scenes+=("$1"); shift;;
  esac
done
[ ${#scenes[@]} -gt 0 ] || { echo "usage: tools/mi3_timing.sh [--spp N] [--rounds R] SCENE.xml..." >&2; exit 2; }
[ -x "$plt" ] || { echo "no $plt: run cargo build --release first" >&2; exit 2; }
[ -f "$mi3" ] || { echo "no $mi3: set MI3 to mi3_render.py" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

plt_args=(--integrator "$integ" --spp "$spp" --seed 1)
mi_args=(--integrator "$integ" --compat --spp "$spp" --seed 1)
if [ -n "$threads" ]; then plt_args+=(--threads "$threads"); fi

# min of a list of numbers
minof() { printf '%s\n' "$@" | sort -g | head -n1; }
# a field of the last JSON line mi3_render.py logged
field() { "$py" -c 'import json,sys; print(json.loads(open(sys.argv[1]).read().splitlines()[-1])[sys.argv[2]])' "$1" "$2"; }

printf '%-28s %5s %9s %9s %9s %9s %9s %8s %8s\n' scene spp plt_s sc_s llvm_s sc_load ll_load plt/llvm plt/sc
for xml in "${scenes[@]}"; do
  name=$(basename "$(dirname "$xml")")/$(basename "$xml" .xml)
  tp=(); ts=(); tl=(); ls=(); ll=()
  for ((r = 0; r < rounds; r++)); do
    t0=$(date +%s.%N)
    "$plt" render "$xml" "${plt_args[@]}" -o "$tmp/plt.exr" >"$tmp/plt.log" 2>&1 ||
      { echo "$name: plt failed:"; tail -3 "$tmp/plt.log"; continue 2; }
    t1=$(date +%s.%N)
    tp+=("$(echo "$t1 - $t0" | bc -l)")
    for v in scalar_spectral llvm_ad_spectral; do
      rm -f "$tmp/$v.jsonl"
      "$py" "$mi3" "$xml" -v "$v" "${mi_args[@]}" -o "$tmp/$v.exr" --json "$tmp/$v.jsonl" >"$tmp/$v.log" 2>&1 ||
        { echo "$name: Mitsuba 3 $v failed:"; tail -3 "$tmp/$v.log"; continue 3; }
    done
    ts+=("$(field "$tmp/scalar_spectral.jsonl" render_s)"); ls+=("$(field "$tmp/scalar_spectral.jsonl" load_s)")
    tl+=("$(field "$tmp/llvm_ad_spectral.jsonl" render_s)"); ll+=("$(field "$tmp/llvm_ad_spectral.jsonl" load_s)")
  done
  p=$(minof "${tp[@]}"); s=$(minof "${ts[@]}"); l=$(minof "${tl[@]}")
  printf '%-28s %5s %9.2f %9.2f %9.2f %9.2f %9.2f %8.2f %8.2f\n' "$name" "$spp" "$p" "$s" "$l" \
    "$(minof "${ls[@]}")" "$(minof "${ll[@]}")" "$(echo "$p / $l" | bc -l)" "$(echo "$p / $s" | bc -l)"
done
