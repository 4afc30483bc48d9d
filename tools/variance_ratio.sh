#!/usr/bin/env bash
# Variance per sample of several integrators, each against its own converged image, robust to
# fireflies: K renders per integrator at a fixed spp with seeds 11, 12, …, the median and the mean of
# their relMSE (`plt compare`), and each median relative to the first integrator's. Times equal-error
# cost: multiply by the cost per sample (tools/plt_instructions.sh) for the time to equal relMSE.
#
#   tools/variance_ratio.sh SCENE.xml DIR [--spp 16] [--seeds 8] [--integrators "bdpt bdpt_plt"]
#
# DIR holds reference-0.exr, reference-1.exr, … in the integrators' order, as
# `plt converge SCENE.xml --own-reference --set integrator=bdpt,bdpt_plt -o DIR` writes them (give it
# the same -D settings, through PLT_ARGS here). One relMSE per seed is what `plt converge`'s budgets
# give too; a caustic's fireflies make that one number swing tenfold, the median of several does not.
set -euo pipefail
plt=${PLT:-target/release/plt}
[ $# -ge 2 ] || { sed -n '2,11p' "$0"; exit 2; }
xml=$1; dir=$2; shift 2
spp=16; seeds=8; integrators="bdpt bdpt_plt"
while [ $# -gt 0 ]; do
  case $1 in
    --spp) spp=$2; shift 2;;
    --seeds) seeds=$2; shift 2;;
    --integrators) integrators=$2; shift 2;;
    *) echo "unknown argument $1" >&2; exit 2;;
  esac
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf '%-10s %5s %6s %12s %12s %8s\n' integr spp seeds median mean ratio
k=0; first=""
for integ in $integrators; do
  ref=$dir/reference-$k.exr
  [ -f "$ref" ] || { echo "no $ref (plt converge --own-reference writes it)" >&2; exit 2; }
  : >"$tmp/rel"
  for ((i = 0; i < seeds; i++)); do
    # shellcheck disable=SC2086
    "$plt" render "$xml" ${PLT_ARGS:-} --integrator "$integ" --spp "$spp" --seed $((11 + i)) -q \
      -o "$tmp/img.exr" >"$tmp/log" 2>&1 || { cat "$tmp/log" >&2; exit 1; }
    "$plt" compare "$tmp/img.exr" "$ref" | sed -E 's/.* relmse=([0-9.e+-]+) .*/\1/' >>"$tmp/rel"
  done
  read -r median mean < <(sort -g "$tmp/rel" | awk '{v[NR] = $1; s += $1}
    END {m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "%.4e %.4e\n", m, s / NR}')
  [ -n "$first" ] || first=$median
  printf '%-10s %5s %6s %12s %12s %8.2f\n' "$integ" "$spp" "$seeds" "$median" "$mean" \
    "$(awk -v a="$median" -v b="$first" 'BEGIN {print a / b}')"
  k=$((k + 1))
done
