#!/usr/bin/env bash
# Parallel scaling and linearity of a render (issue 14): CPU time / wall time on T threads, and the
# render time against spp and against the pixel count (4 points each).
#
#   tools/scaling.sh SCENE.xml [--integrator path] [--threads 2] [--spp "4 8 16 32"] [--sizes "64 128 181 256"]
#
# - Scaling: the whole process's (user + sys) / elapsed at the largest spp, on --threads threads. On a
#   shared machine the wall-time ratio of 1 and 2 threads is noisy; CPU/wall only needs the process's
#   own threads busy (≥ 1.9 on 2 threads is the goal). Load and write are included, so it is a lower bound.
# - Linearity: the render time of plt's summary line (no load, no write) per spp at the scene's own
#   size, and per square film size at the smallest spp; each is printed with time / (spp or pixels)
#   relative to the first point (1.00 everywhere = linear).
# Film sizes are set in a temporary copy of the scene beside it (so relative paths resolve), removed
# on exit.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
plt=${PLT:-$here/target/release/plt}
py=${PYTHON:-python3}
[ $# -ge 1 ] || { sed -n 2,14p "$0"; exit 2; }
xml=$1; shift
integ=path; threads=2; spps="4 8 16 32"; sizes="64 128 181 256"
while [ $# -gt 0 ]; do
  case $1 in
    --integrator) integ=$2; shift 2;;
    --threads) threads=$2; shift 2;;
    --spp) spps=$2; shift 2;;
    --sizes) sizes=$2; shift 2;;
    *) echo "unknown option $1" >&2; exit 2;;
  esac
done
[ -x "$plt" ] || { echo "no $plt: run cargo build --release first" >&2; exit 2; }
tmp=$(mktemp -d)
copies=()
cleanup() { rm -rf "$tmp"; for c in "${copies[@]}"; do rm -f "$c"; done; }
trap cleanup EXIT

# render XML SPP -> "wall cpu render_s" (render_s from the summary line)
render() {
  /usr/bin/time -f '%e %U %S' -o "$tmp/time" "$plt" render "$1" --integrator "$integ" --spp "$2" \
    --threads "$threads" --seed 1 -q -o "$tmp/out.exr" >"$tmp/log" 2>&1 ||
    { echo "plt failed on $1:" >&2; tail -3 "$tmp/log" >&2; exit 1; }
  read -r wall user sys <"$tmp/time"
  rs=$(grep -oE ' [0-9.]+ s, [0-9.]+ Msamples/s' "$tmp/log" | tail -n1 | awk '{print $1}')
  echo "$wall $(echo "$user + $sys" | bc -l) $rs"
}

echo "scene $xml, $integ, $threads threads"
echo "-- spp at the scene's own size"
printf '%6s %9s %9s %9s %8s %10s\n' spp wall_s cpu_s render_s cpu/wall t/spp_rel
first=""
for s in $spps; do
  read -r wall cpu rs < <(render "$xml" "$s")
  per=$(echo "$rs / $s" | bc -l); [ -n "$first" ] || first=$per
  printf '%6s %9.2f %9.2f %9.2f %8.2f %10.2f\n' "$s" "$wall" "$cpu" "$rs" "$(echo "$cpu / $wall" | bc -l)" \
    "$(echo "$per / $first" | bc -l)"
done

spp0=${spps%% *}
echo "-- square film sizes at $spp0 spp"
printf '%6s %9s %9s %10s\n' size pixels render_s t/px_rel
first=""
for n in $sizes; do
  copy=$(dirname "$xml")/.scaling-$n-$$.xml; copies+=("$copy")
  "$py" - "$xml" "$copy" "$n" <<'EOF'
import sys, xml.etree.ElementTree as ET
src, dst, n = sys.argv[1], sys.argv[2], sys.argv[3]
tree = ET.parse(src)
films = tree.getroot().findall('.//film')
if not films:
    sys.exit(f'{src}: no <film> to resize')
for film in films:
    for name in ('width', 'height'):
        el = film.find(f"integer[@name='{name}']")
        if el is None:
            el = ET.SubElement(film, 'integer', name=name)
        el.set('value', n)
    for crop in film.findall("integer"):
        if crop.get('name', '').startswith('crop'):
            film.remove(crop)
tree.write(dst)
EOF
  read -r _ _ rs < <(render "$copy" "$spp0")
  px=$((n * n)); per=$(echo "$rs / $px" | bc -l); [ -n "$first" ] || first=$per
  printf '%6s %9s %9.3f %10.2f\n' "$n" "$px" "$rs" "$(echo "$per / $first" | bc -l)"
done
