#!/usr/bin/env bash
# Re-render a regression reference and measure the noise the regression test must tolerate.
#
#   tools/make_reference.sh SCENE.xml REFERENCE.exr [REF_SPP] [TEST_SPP] [SEEDS]
#
# Renders SCENE.xml at 64x64 (-D res=64) with REF_SPP (default 8192) samples per pixel, seed 0, into
# REFERENCE.exr, then renders the regression test's TEST_SPP (default 64) image with seeds 1..SEEDS
# (default 8) and prints each seed's `plt compare` line against the new reference. Set the bounds in
# the scene's test under tests/regression/ from the worst seed. For example:
#
#   tools/make_reference.sh mitsuba_scenes/cornell-box/cornell-box.xml tests/references/cornell-box-64.exr
#
# Run from the project root after `cargo build --release`.
set -euo pipefail
plt=${PLT:-target/release/plt}
[ $# -ge 2 ] || { sed -n '2,13p' "$0"; exit 2; }
scene=$1; ref=$2; ref_spp=${3:-8192}; test_spp=${4:-64}; seeds=${5:-8}
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$plt" render "$scene" -D res=64 --spp "$ref_spp" --seed 0 -o "$ref"
for seed in $(seq 1 "$seeds"); do
  "$plt" render "$scene" -D res=64 --spp "$test_spp" --seed "$seed" -o "$tmp/s.exr" 2>/dev/null
  printf 'seed %2d  %s\n' "$seed" "$("$plt" compare "$tmp/s.exr" "$ref")"
done
