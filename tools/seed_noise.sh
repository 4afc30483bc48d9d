#!/usr/bin/env bash
# Seed-to-seed noise of our own renders: renders each scene twice with different seeds and prints
# `plt compare` of one against the other (relMSE ≈ twice the per-image variance term).
#
#   tools/seed_noise.sh [--integrator TYPE] [--spp N] SCENE.xml...
#
# Run from the project root after `cargo build --release`. Pass -D settings through PLT_ARGS.
set -euo pipefail
plt=${PLT:-target/release/plt}
integ=path; spp=64; scenes=()
while [ $# -gt 0 ]; do
  case $1 in
    --integrator) integ=$2; shift 2;;
    --spp) spp=$2; shift 2;;
    *) scenes+=("$1"); shift;;
  esac
done
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for xml in "${scenes[@]}"; do
  ok=1
  for seed in 1 2; do
    # shellcheck disable=SC2086
    "$plt" render "$xml" ${PLT_ARGS:-} --integrator "$integ" --spp "$spp" --seed "$seed" -o "$tmp/$seed.exr" \
      >"$tmp/log" 2>&1 || { ok=0; break; }
  done
  if [ $ok = 1 ]; then
    printf '%-60s %s\n' "$xml" "$("$plt" compare "$tmp/1.exr" "$tmp/2.exr")"
  else
    printf '%-60s render failed: %s\n' "$xml" "$(grep -m1 -i error "$tmp/log" | cut -c1-100)"
  fi
done
