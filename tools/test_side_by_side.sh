#!/usr/bin/env bash
# CI's check of tools/side_by_side's page on our own renders (no Mitsuba 3; Mitsuba 0.6 played by
# a stand-in executable that checks what it is given and returns one of our renders), and of
# --check-page: it passes on the page and fails on the page with an image removed. With Chromium
# installed the check opens the page in it; without, --check-page says SKIPPED and checks only
# that the page's images exist: those checks are then counted as skipped, not passed, and with
# REQUIRE_CHROMIUM=1 (as .ci/run sets) a missing Chromium fails the test.
#
#   tools/test_side_by_side.sh     (from the project root, after cargo build --release -p plt)
set -euo pipefail
cd "$(dirname "$0")/.."
plt=${PLT:-$PWD/target/release/plt}
export PLT=$plt
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
passed=0; failed=0; skipped=0
ok() { echo "  ok   $*"; passed=$((passed + 1)); }
skip() { echo "  skip $*"; skipped=$((skipped + 1)); }
bad() { echo "  FAIL $*"; failed=$((failed + 1)); }
check() { local what=$1; shift; if "$@" >"$tmp/out" 2>&1; then ok "$what"; else bad "$what"; sed 's/^/       /' "$tmp/out"; fi; }
scene=mitsuba_scenes/cornell-box/cornell-box.xml
have_chromium=0
for c in chromium chromium-browser google-chrome; do command -v "$c" >/dev/null && have_chromium=1; done
if [ "$have_chromium" = 0 ] && [ "${REQUIRE_CHROMIUM:-0}" = 1 ]; then
  bad "headless Chromium is required (REQUIRE_CHROMIUM=1) but none is installed (apt-get install chromium)"
fi

"$plt" render "$scene" -D res=32 --spp 4 --seed 9 -q -o "$tmp/fake06.exr" 2>/dev/null
cat >"$tmp/mitsuba" <<'SH'
#!/usr/bin/env bash
# a stand-in for Mitsuba 0.6's mitsuba: records its arguments and the scene copy it was given
out=; for ((i = 1; i <= $#; i++)); do [ "${!i}" = -o ] && { j=$((i + 1)); out=${!j}; }; done
scene=${!#}
printf '%s\n' "$@" >"$FAKE_LOG.args"
cp "$scene" "$FAKE_LOG.xml"
cp "$FAKE_EXR" "$out.exr"
echo "Render time: 12ms"
SH
chmod +x "$tmp/mitsuba"
echo "== tools/side_by_side on our renders, Mitsuba 0.6 stand-in"
check "the report is written" env FAKE_EXR="$tmp/fake06.exr" FAKE_LOG="$tmp/m06" \
  tools/side_by_side "$scene" -D res=32 --spp 4 --no-mitsuba3 --mitsuba06 "$tmp/mitsuba" \
  --budgets 0.2,0.4 -o "$tmp/report"
page=$tmp/report/index.html
check "the page names path, bdpt and Mitsuba 0.6 bdpt, with their differences" \
  grep -q 'plt-path.png.*' "$page"
for f in plt-path.png plt-bdpt.png plt-bdpt-diff.png plt-bdpt_plt.png plt-bdpt_plt-diff.png mitsuba06-bdpt.png mitsuba06-bdpt-diff.png converge/converge.png; do
  check "... and shows $f" grep -q "src=\"$f\"" "$page"
done
check "the table has a row per renderer (path is the reference; bdpt, bdpt_plt, Mitsuba 0.6)" \
  test "$(grep -c '^<tr><td>' "$page")" = 4
check "missing renderers are listed as skipped" grep -q 'Mitsuba 3: not asked for' "$page"
check "Mitsuba 0.6 was given a copy with a bdpt integrator keeping maxDepth" \
  grep -q '<integrator type="bdpt"><integer name="maxDepth" value="65"' "$tmp/m06.xml"
check "... the sample count" grep -q 'name="sampleCount" value="4"' "$tmp/m06.xml"
check "... an hdrfilm" grep -q '<film type="hdrfilm"' "$tmp/m06.xml"
check "... and -D passed through" grep -qx 'res=32' "$tmp/m06.args"
check "... the copy is removed" test -z "$(find mitsuba_scenes/cornell-box -name '.cornell-box.*')"
check "its RGB output is noted on the page" grep -q 'the RGB of its film' "$page"
if [ "$have_chromium" = 1 ]; then
  check "--check-page passes on the page (Chromium)" tools/side_by_side --check-page "$page"
  sed 's/^/       /' "$tmp/out"
else
  skip "--check-page in Chromium: no Chromium here (apt-get install chromium)"
fi
if [ "$have_chromium" = 1 ]; then
  cp "$tmp/report/plt-bdpt-diff.png" "$tmp/keep.png"
  echo "not a PNG" >"$tmp/report/plt-bdpt-diff.png"
  if tools/side_by_side --check-page "$page" >"$tmp/out" 2>&1; then bad "--check-page fails on a corrupt image (Chromium)"
  else ok "--check-page fails on a corrupt image (Chromium): $(grep -m1 'console' "$tmp/out" | sed 's/^ *//' | cut -c1-120)"; fi
  mv "$tmp/keep.png" "$tmp/report/plt-bdpt-diff.png"
else
  skip "the corrupt-image check needs Chromium (apt-get install chromium)"
fi
rm "$tmp/report/plt-bdpt-diff.png"
if tools/side_by_side --check-page "$page" >"$tmp/out" 2>&1; then bad "--check-page fails on a missing image"
else ok "--check-page fails on a missing image: $(grep -m1 'plt-bdpt-diff' "$tmp/out" | sed 's/^ *//')"; fi
echo "side_by_side: $passed passed, $failed failed, $skipped skipped"
[ "$failed" -eq 0 ]
