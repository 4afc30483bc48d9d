#!/usr/bin/env bash
# relMSE of our render against a reference as the sample count doubles.
#
#   tools/convergence.sh SCENE.xml REF.exr [--integrator TYPE] [--from 4] [--to 256]
#
# For an unbiased renderer relMSE falls as 1/spp until it reaches the reference's own noise; a plateau
# above that floor indicates a systematic difference. Prints one `plt compare` line per spp.
set -euo pipefail
plt=${PLT:-target/release/plt}
xml=$1; ref=$2; shift 2
integ=path; from=4; to=256
while [ $# -gt 0 ]; do
  case $1 in
    --integrator) integ=$2; shift 2;;
    --from) from=$2; shift 2;;
    --to) to=$2; shift 2;;
    *) echo "unknown option $1" >&2; exit 2;;
  esac
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
spp=$from
while [ "$spp" -le "$to" ]; do
  "$plt" render "$xml" --integrator "$integ" --spp "$spp" --seed 1 -o "$tmp/o.exr" 2>/dev/null
  printf 'spp %6d  %s\n' "$spp" "$("$plt" compare "$tmp/o.exr" "$ref")"
  spp=$((spp * 2))
done
