#!/usr/bin/env bash
# Re-render a regression reference and measure the tolerance its regression test needs.
#
#   tools/make_reference.sh SCENE.xml [REF_SPP] [TEST_SPP] [SEEDS]
#
# SCENE.xml is a demo scene under mitsuba_scenes/ (FOLDER/NAME.xml). Renders it at 64x64 (-D res=64)
# with REF_SPP (default 8192) samples per pixel, seed 0, into tests/references/NAME-64.exr, then
# renders the regression test's TEST_SPP (default 64) image with seeds 1..SEEDS (default 8), prints
# each seed's `plt compare` line against the new reference, and at the end the measured tolerance
# as the line of the table in tests/regression/scenes.rs to add or replace:
#
#   name: "FOLDER/NAME.xml", TEST_SPP, WORST_RELMSE, WORST_MEAN_DEVIATION;
#
# REF_SPP `keep` measures against the committed reference without re-rendering it.
#
# Regenerate every reference (run from the project root; builds plt as needed):
#
#   for s in cornell-box/cornell-box material-preview/material-preview sunsky/sunsky caustic/caustic gltf/iridescent; do
#       tools/make_reference.sh mitsuba_scenes/$s.xml; done
#
# bdpt_plt's demos are slower per sample; their references use fewer samples (each about a minute
# on two cores, the LED's four) and their tests the spp of tests/regression/scenes.rs:
#
#   tools/make_reference.sh mitsuba_scenes/grating-disc/grating-disc-sun.xml 512 32
#   tools/make_reference.sh mitsuba_scenes/grating-disc/grating-disc-led.xml 128 4
#   tools/make_reference.sh mitsuba_scenes/twin-scarab/twin-scarab.xml 1024 32
#   tools/make_reference.sh mitsuba_scenes/stressed-window/stressed-window.xml 256 8
#   tools/make_reference.sh mitsuba_scenes/stressed-window/stressed-window-sky.xml 256 8
#   tools/make_reference.sh mitsuba_scenes/brewster/brewster.xml 512 16
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,30p' "$0"; exit 2; }
cargo build --release -q -p plt
plt=${PLT:-target/release/plt}
scene=$1; ref_spp=${2:-8192}; test_spp=${3:-64}; seeds=${4:-8}
rel=${scene#*mitsuba_scenes/}
name=$(basename "$scene" .xml)
ref=tests/references/$name-64.exr
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
if [ "$ref_spp" != keep ]; then
  "$plt" render "$scene" -D res=64 --spp "$ref_spp" --seed 0 -q -o "$tmp/ref.exr"
  cp "$tmp/ref.exr" "$ref"
fi
worst=0; dev=0
for seed in $(seq 1 "$seeds"); do
  "$plt" render "$scene" -D res=64 --spp "$test_spp" --seed "$seed" -q -o "$tmp/s.exr" 2>/dev/null
  line=$("$plt" compare "$tmp/s.exr" "$ref")
  printf 'seed %2d  %s\n' "$seed" "$line"
  r=$(sed -n 's/.*relmse=\([^ ]*\).*/\1/p' <<<"$line")
  m=$(sed -n 's/.*mean_ratio=\([^ ]*\).*/\1/p' <<<"$line")
  worst=$(awk -v a="$worst" -v b="$r" 'BEGIN { print (b > a ? b : a) }')
  dev=$(awk -v a="$dev" -v b="$m" 'BEGIN { d = b - 1; if (d < 0) d = -d; print (d > a ? d : a) }')
done
id=$(tr -- '-' '_' <<<"$name")
echo "measured over $seeds seeds: worst relMSE $worst, worst |mean ratio - 1| $dev"
echo "    $id: \"$rel\", $test_spp, $worst, $dev;"
