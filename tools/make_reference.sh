#!/usr/bin/env bash
# Re-render a regression reference and measure the noise the regression test must tolerate.
#
#   tools/make_reference.sh [REF_SPP] [TEST_SPP] [SEEDS]
#
# Renders mitsuba_scenes/cornell-box at 64x64 with REF_SPP (default 8192) samples per pixel, seed 0,
# into tests/references/cornell-box-64.exr, then renders the regression test's TEST_SPP (default 64)
# image with seeds 1..SEEDS (default 8) and prints each seed's `plt compare` line against the new
# reference. Set the bounds in tests/regression/cornell_box.rs from the worst seed.
# Run from the project root after `cargo build --release`.
set -euo pipefail
plt=${PLT:-target/release/plt}
ref_spp=${1:-8192}; test_spp=${2:-64}; seeds=${3:-8}
scene=mitsuba_scenes/cornell-box/cornell-box.xml
ref=tests/references/cornell-box-64.exr
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
"$plt" render "$scene" -D res=64 --spp "$ref_spp" --seed 0 -o "$ref"
for seed in $(seq 1 "$seeds"); do
  "$plt" render "$scene" -D res=64 --spp "$test_spp" --seed "$seed" -o "$tmp/s.exr" 2>/dev/null
  printf 'seed %2d  %s\n' "$seed" "$("$plt" compare "$tmp/s.exr" "$ref")"
done
