#!/usr/bin/env bash
# Instructions per sample of bdpt and of bdpt_plt (the scene's own model), counted by callgrind:
# deterministic, so two builds or two integrators compare exactly even on a loaded machine
# (tools/plt_cost.sh measures the same in CPU time).
#
#   tools/plt_instructions.sh [--res N] [--spp N] [--wavelengths N] SCENE.xml[:RES]...
#
# For each scene it renders with `bdpt` and with `bdpt_plt` under valgrind's callgrind, on one thread,
# with the same wavelength count (default 4), at RES² (default 32; `:RES` after a scene overrides it),
# once with N spp (default 5) and once with 1 spp, and prints (I_N − I_1)/((N − 1)·RES²) for each
# integrator and their ratio, so that loading, BVH building and writing drop out. The scene's
# `$res`, `$spp` and `$wavelengths` parameters are set too, for scenes that read them.
#
# Run from the project root after `cargo build --release -p plt`; PLT=path picks another binary.
set -euo pipefail
plt=${PLT:-target/release/plt}
res=32; spp=5; wavelengths=4; scenes=()
while [ $# -gt 0 ]; do
  case $1 in
    --res) res=$2; shift 2;;
    --spp) spp=$2; shift 2;;
    --wavelengths) wavelengths=$2; shift 2;;
    -h|--help) sed -n '2,14p' "$0"; exit 0;;
    -*) echo "unknown option $1" >&2; exit 2;;
    *) scenes+=("$1"); shift;;
  esac
done
[ ${#scenes[@]} -gt 0 ] || { sed -n '2,14p' "$0"; exit 2; }
[ "$spp" -ge 2 ] || { echo "--spp must be at least 2" >&2; exit 2; }
[ -x "$plt" ] || { echo "$plt not found: cargo build --release -p plt (or set PLT)" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "valgrind not found" >&2; exit 2; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# Instructions of one render (callgrind's total).
count() {
  local scene=$1 integrator=$2 n=$3 r=$4
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$plt" render "$scene" \
    -D res="$r" -D spp="$n" -D wavelengths="$wavelengths" --spp "$n" --wavelengths "$wavelengths" \
    --threads 1 --integrator "$integrator" -o "$tmp/out.exr" >"$tmp/log" 2>&1 \
    || { echo "render failed: $scene ($integrator):" >&2; tail -5 "$tmp/log" >&2; exit 1; }
  grep -o 'Collected : [0-9]*' "$tmp/log" | awk '{print $3}'
}

printf '%-28s %5s %10s %10s %7s\n' scene res bdpt bdpt_plt ratio
for spec in "${scenes[@]}"; do
  scene=${spec%%:*}; r=$res
  [ "$spec" != "$scene" ] && r=${spec##*:}
  per=()
  for integrator in bdpt bdpt_plt; do
    hi=$(count "$scene" "$integrator" "$spp" "$r"); lo=$(count "$scene" "$integrator" 1 "$r")
    per+=("$(( (hi - lo) / ((spp - 1) * r * r) ))")
  done
  printf '%-28s %5s %10s %10s %7s\n' "$(basename "$scene" .xml)" "$r" "${per[0]}" "${per[1]}" \
    "$(awk -v a="${per[1]}" -v b="${per[0]}" 'BEGIN { printf "%.3f", a / b }')"
done
