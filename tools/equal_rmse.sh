#!/usr/bin/env bash
# Time to equal error: renders SCENE with each integrator at increasing sample counts, compares each
# image with REF (`plt compare`) and prints seconds, samples/s, RMSE and relMSE; then, per
# integrator, the time its longest render would need to reach the error of the last integrator's
# longest render — by RMSE (t·(rmse/target)²: RMSE² ∝ 1/t for an unbiased estimator once the
# noise dominates) and by relMSE (t·relmse/target, the measure the validation tables use, which
# does not let a few very bright pixels dominate). The ratio of those times is the speed-up at
# equal error, measured side by side in one run.
#
#   tools/equal_rmse.sh SCENE.xml REF.exr [--integrators "path bdpt"] [--spp "16 64 256"] [--threads N]
#
# Run from the project root after `cargo build --release`; -D settings through PLT_ARGS.
set -euo pipefail
plt=${PLT:-target/release/plt}
[ $# -ge 2 ] || { sed -n '2,10p' "$0"; exit 2; }
xml=$1; ref=$2; shift 2
integrators="path bdpt"; spps="16 64 256"; threads=0
while [ $# -gt 0 ]; do
  case $1 in
    --integrators) integrators=$2; shift 2;;
    --spp) spps=$2; shift 2;;
    --threads) threads=$2; shift 2;;
    *) echo "unknown argument $1" >&2; exit 2;;
  esac
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf '%-8s %6s %9s %12s %12s %12s\n' integr spp seconds Msamples/s rmse relmse
: >"$tmp/last"
for integ in $integrators; do
  for spp in $spps; do
    # shellcheck disable=SC2086
    line=$("$plt" render "$xml" ${PLT_ARGS:-} --integrator "$integ" --spp "$spp" --threads "$threads" \
      -o "$tmp/img.exr" 2>&1 | tail -1)
    secs=$(sed -E 's/.* ([0-9.]+) s, .*/\1/' <<<"$line")
    msps=$(sed -E 's/.* ([0-9.]+) Msamples\/s.*/\1/' <<<"$line")
    stats=$("$plt" compare "$tmp/img.exr" "$ref")
    rmse=$(sed -E 's/^rmse=([0-9.e+-]+) .*/\1/' <<<"$stats")
    relmse=$(sed -E 's/.* relmse=([0-9.e+-]+) .*/\1/' <<<"$stats")
    printf '%-8s %6s %9s %12s %12s %12s\n' "$integ" "$spp" "$secs" "$msps" "$rmse" "$relmse"
    last="$integ $secs $rmse $relmse"
  done
  echo "$last" >>"$tmp/last"
done
read -r _ _ trmse trel < <(tail -1 "$tmp/last")
echo "time to reach rmse $trmse / relmse $trel (from each integrator's longest render):"
awk -v tr="$trmse" -v tl="$trel" '{printf "  %-8s %10.2f s by rmse %10.2f s by relmse\n", $1, $2*($3/tr)^2, $2*$4/tl}' "$tmp/last"
