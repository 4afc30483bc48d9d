#!/usr/bin/env bash
# Is a Mitsuba 3 reference biased by its sampler? Renders SCENE (a Mitsuba 0.6 XML file) at a small size
# with Mitsuba 3 twice, once with the scene's own sampler and once with `independent`, and with plt's
# `path` once, all at the same spp and size; then prints the mean ratios of the three images. An unbiased
# sampler makes both Mitsuba 3 images agree within noise; the measurement that found Mitsuba 3's
# `ldsampler` 1.6 % dark on mitsuba-veach-bidir (see the README's Validation section).
#
#   tools/sampler_bias.sh SCENE.xml [SPP (1024)] [WIDTH (192)] [HEIGHT (144)]
#
# Needs Mitsuba 3's render script (MI3_RENDER, default ../shared/tools/mi3_render.py) and a plt build
# (PLT, default target/release/plt). Scratch files go to a temporary folder next to the scene (so that its
# relative paths resolve) and to a temporary folder, all removed at the end.
set -euo pipefail
[ $# -ge 1 ] || { sed -n '2,12p' "$0"; exit 2; }
xml=$1; spp=${2:-1024}; width=${3:-192}; height=${4:-144}
plt=${PLT:-target/release/plt}
mi3=${MI3_RENDER:-../shared/tools/mi3_render.py}
[ -f "$mi3" ] || { echo "sampler_bias.sh: Mitsuba 3's render script not found at $mi3 (set MI3_RENDER)" >&2; exit 2; }
[ -x "$plt" ] || { echo "sampler_bias.sh: no plt binary at $plt (cargo build --release, or set PLT)" >&2; exit 2; }
dir=$(cd "$(dirname "$xml")" && pwd)
tmp=$(mktemp -d); own="$dir/.sampler_bias_own.xml"; ind="$dir/.sampler_bias_independent.xml"
trap 'rm -rf "$tmp" "$own" "$ind"' EXIT
# The same scene with the film resized, and a copy of it with every sampler made `independent`.
python3 - "$xml" "$own" "$ind" "$width" "$height" <<'EOF'
import sys, xml.etree.ElementTree as ET
src, own, ind, w, h = sys.argv[1:]
tree = ET.parse(src)
for film in tree.iter('film'):
    for c in film:
        if c.get('name') == 'width': c.set('value', w)
        if c.get('name') == 'height': c.set('value', h)
tree.write(own)
samplers = [s.get('type') for s in tree.iter('sampler')]
for s in tree.iter('sampler'): s.set('type', 'independent')
tree.write(ind)
print('scene sampler:', ', '.join(samplers) or 'none (Mitsuba default)')
EOF
python3 "$mi3" "$own" --integrator path --spp "$spp" --seed 3 -o "$tmp/mi3_own.exr" | grep '^\[render\]'
python3 "$mi3" "$ind" --integrator path --spp "$spp" --seed 3 -o "$tmp/mi3_independent.exr" | grep '^\[render\]'
"$plt" render "$own" -q --integrator path --spp "$spp" --seed 3 -o "$tmp/plt.exr" | tail -1
for pair in "mi3_own mi3_independent" "plt mi3_independent" "plt mi3_own"; do
  read -r a b <<<"$pair"
  printf '%-16s / %-16s %s\n' "$a" "$b" "$("$plt" compare "$tmp/$a.exr" "$tmp/$b.exr")"
done
