#!/usr/bin/env bash
# Cost per sample of bdpt_plt against bdpt (issue 13's goal: ≤ 1.3× radiometric/polarimetric,
# ≤ 1.5× coherent), per scene and per light-state model.
#
#   tools/plt_cost.sh [--res N] [--spp N] [--wavelengths N] [--rounds N] [--models "m1 m2"] SCENE.xml[:RES]...
#
# For each scene it renders with `bdpt` and with `bdpt_plt` under every model up to the scene's own
# (`plt check`'s `model = auto`: radiometric < polarimetric < coherent; `--models` picks others), on one
# thread, with the same wavelength count (`--wavelengths`, default 4), at RES² (default 64; `:RES`
# after a scene overrides it) and measures the CPU time (perf's task-clock, else user + sys) of a
# render of N spp (default 16) minus that of a render of 1 spp, so that loading, BVH building and
# writing drop out: (t_N − t_1)/((N − 1)·RES²) is the time per sample. The renders are interleaved
# (every setting once per round) and each time is the minimum over the rounds (default 3), the least
# disturbed by other work on the machine. Prints one row per scene: the auto model, µs/sample of
# bdpt (bdpt_us), and µs/sample and the ratio to bdpt per model.
#
# The model is the integrator's `model` parameter: each bdpt_plt run renders a copy of the scene
# (beside it, so that relative paths resolve; removed on exit) whose integrator is bdpt_plt with
# that model — the scene's own bdpt_plt element with all its settings (sceneUnit, …), or for another
# integrator bdpt_plt with its maxDepth/rrDepth, as `--integrator bdpt_plt` would build it.
#
# Run from the project root after `cargo build --release -p plt`; -D settings through PLT_ARGS.
set -euo pipefail
plt=${PLT:-target/release/plt}
res=64; spp=16; wavelengths=4; rounds=3; models=""; scenes=()
while [ $# -gt 0 ]; do
  case $1 in
    --res) res=$2; shift 2;;
    --spp) spp=$2; shift 2;;
    --wavelengths) wavelengths=$2; shift 2;;
    --rounds) rounds=$2; shift 2;;
    --models) models=$2; shift 2;;
    -h|--help) sed -n '2,21p' "$0"; exit 0;;
    -*) echo "unknown option $1" >&2; exit 2;;
    *) scenes+=("$1"); shift;;
  esac
done
[ ${#scenes[@]} -gt 0 ] || { sed -n '2,21p' "$0"; exit 2; }
[ "$spp" -ge 2 ] || { echo "--spp must be at least 2" >&2; exit 2; }
[ -x "$plt" ] || { echo "$plt not found: cargo build --release -p plt (or set PLT)" >&2; exit 2; }

tmp=$(mktemp -d)
copies=()
cleanup() { rm -rf "$tmp"; [ ${#copies[@]} -eq 0 ] || rm -f "${copies[@]}"; }
trap cleanup EXIT

# The CPU time (ms) of one command, by the best clock available.
if perf stat -x, -e task-clock -o "$tmp/probe" true 2>/dev/null && grep -q task-clock "$tmp/probe"; then
  clock="perf task-clock"
  cpu_ms() { perf stat -x, -e task-clock -o "$tmp/perf" "$@" >/dev/null 2>"$tmp/log" || return 1
             awk -F, '$3 ~ /^task-clock/ {print $1}' "$tmp/perf"; }
elif [ -x /usr/bin/time ]; then
  clock="user+sys (/usr/bin/time)"
  cpu_ms() { /usr/bin/time -f '%U %S' -o "$tmp/time" "$@" >/dev/null 2>"$tmp/log" || return 1
             awk '{print 1000 * ($1 + $2)}' "$tmp/time"; }
else
  clock="user+sys (bash times)"
  cpu_ms() { bash -c '"$@" >/dev/null 2>"'"$tmp/log"'" || exit 1; times' _ "$@" >"$tmp/times" || return 1
             tail -1 "$tmp/times" | awk '{ t = 0; for (i = 1; i <= 2; i++) { split($i, a, "m");
               t += a[1] * 60 + a[2] } print 1000 * t }'; }
fi

# A copy of scene $1 beside it whose integrator is bdpt_plt with model $2; prints its path.
model_copy() {
  local out
  out="$(dirname "$1")/.plt_cost.$$.$2.$(basename "$1")"
  python3 - "$1" "$2" "$out" <<'EOF'
import re, sys
src, model, out = sys.argv[1:4]
text = open(src, encoding="utf-8").read()
model_el = f'<string name="model" value="{model}"/>'
m = re.search(r'<integrator\b([^>]*?)(/>|>(.*?)</integrator>)', text, re.S)
if m:
    t = re.search(r'type\s*=\s*"([^"]*)"', m.group(1))
    kind = (t.group(1) if t else "").lower()
    body = m.group(3) or ""
    if kind in ("bdpt_plt", "plt"):
        body = re.sub(r'<string\s+name\s*=\s*"model"[^>]*/>', "", body)
    else:
        body = "".join(re.findall(r'<integer\s+name\s*=\s*"(?:maxDepth|rrDepth)"[^>]*/>', body))
    new = f'<integrator type="bdpt_plt">{body}{model_el}</integrator>'
    text = text[: m.start()] + new + text[m.end() :]
else:
    s = re.search(r"<scene\b[^>]*>", text)
    text = text[: s.end()] + f'<integrator type="bdpt_plt">{model_el}</integrator>' + text[s.end() :]
open(out, "w", encoding="utf-8").write(text)
EOF
  echo "$out"
}

echo "# plt_cost: ${spp} spp minus 1 spp, ${wavelengths} wavelengths, 1 thread, min of ${rounds} rounds, ${clock}"
printf '%-52s %-13s %9s' scene auto bdpt_us
all_models="radiometric polarimetric coherent"
for m in $all_models; do printf ' %9s %6s' "${m:0:5}_us" ratio; done
echo
for arg in "${scenes[@]}"; do
  xml=${arg%%:*}; r=$res
  [ "$arg" = "$xml" ] || r=${arg#*:}
  # shellcheck disable=SC2086
  auto=$("$plt" check "$xml" ${PLT_ARGS:-} -D res="$r" --integrator bdpt_plt 2>/dev/null |
         sed -n 's/^model (auto) \([a-z]*\).*/\1/p')
  [ -n "$auto" ] || { printf '%-52s check failed\n' "$xml"; continue; }
  want=$models
  if [ -z "$want" ]; then
    for m in $all_models; do want="$want $m"; [ "$m" = "$auto" ] && break; done
  fi
  # Settings: "bdpt" and one per model, each with its scene file and integrator flag.
  names=(bdpt); files=("$xml"); flags=("--integrator bdpt")
  for m in $want; do
    names+=("$m"); files+=("$(model_copy "$xml" "$m")"); flags+=(""); copies+=("${files[-1]}")
  done
  declare -A best=()
  failed=""
  for _ in $(seq "$rounds"); do
    for i in "${!names[@]}"; do
      for n in "$spp" 1; do
        # shellcheck disable=SC2086
        t=$(cpu_ms "$plt" render "${files[$i]}" ${PLT_ARGS:-} -D res="$r" ${flags[$i]} --spp "$n" \
            --threads 1 --wavelengths "$wavelengths" --quiet -o "$tmp/img.exr") ||
          { failed="${names[$i]}: $(grep -m1 -i error "$tmp/log" | cut -c1-80)"; break 3; }
        k="${names[$i]}/$n"
        if [ -z "${best[$k]:-}" ] || awk -v a="$t" -v b="${best[$k]}" 'BEGIN { exit !(a < b) }'; then
          best[$k]=$t
        fi
      done
    done
  done
  printf '%-52s %-13s' "$xml ($r²)" "$auto"
  if [ -n "$failed" ]; then echo " render failed: $failed"; unset best; continue; fi
  per() { awk -v a="${best[$1/$spp]}" -v b="${best[$1/1]}" -v n="$spp" -v p="$((r * r))" \
            'BEGIN { printf "%.3f", 1000 * (a - b) / ((n - 1) * p) }'; }
  base=$(per bdpt)
  printf ' %9s' "$base"
  for m in $all_models; do
    if [[ " $want " == *" $m "* ]]; then
      us=$(per "$m")
      printf ' %9s %6s' "$us" "$(awk -v a="$us" -v b="$base" 'BEGIN { printf "%.2f", a / b }')"
    else
      printf ' %9s %6s' - -
    fi
  done
  echo
  unset best
done
