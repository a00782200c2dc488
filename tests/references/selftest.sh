#!/usr/bin/env bash
# tests/references/selftest.sh — proves the reference-case machinery (scripts/run-reference-case,
# scripts/update-references, case.json + profiles) can pass and can fail, with a fake renderer
# that writes constant-colour frames (oiiotool) and can crash, exit 1 or skip a frame.
#   usage: selftest.sh MOBRENDER SOURCE_DIR
set -u
M="$1" SRC="$2"
command -v oiiotool >/dev/null || { echo "SKIP: oiiotool (openimageio-tools) is not installed"; exit 77; }
T="$(mktemp -d "${TMPDIR:-/tmp}/mr-refs-selftest.XXXXXX")"
trap 'rm -rf "$T"' EXIT
R="$SRC/scripts/run-reference-case" U="$SRC/scripts/update-references"
refs="$T/refs"
mkdir -p "$refs/strictcase" "$refs/loosecase"
cp "$SRC/tests/references/profiles.json" "$SRC/tests/references/case-info.cmake" "$refs/"
touch "$T/scene.json"
for c in strict loose; do
  cat > "$refs/${c}case/case.json" <<EOF
{ "description": "self-test case, $c profile", "scene": "$T/scene.json", "frames": "1-2",
  "look": "albedo", "profile": "$c", "output": "img.##.png", "render_args": ["--spp", "1"] }
EOF
done
cat > "$T/fake-render" <<'EOF'
#!/usr/bin/env bash
# fake `mobrender render SCENE --frames A-B -o PATTERN …`; FAKE_MODE picks the behaviour
[ "$1" = render ] || exit 9
shift; scene="$1"; shift
while [ $# -gt 0 ]; do case "$1" in --frames) frames="$2"; shift 2 ;; -o) pat="$2"; shift 2 ;; *) shift ;; esac; done
[ -f "$scene" ] || exit 3
case "${FAKE_MODE:-ok}" in
  crash) kill -SEGV $$ ;;
  exit1) echo "fake: something went wrong" >&2; exit 1 ;;
esac
img="$(dirname "$0")/ok.png"; [ "${FAKE_MODE:-ok}" = nudge ] && img="$(dirname "$0")/nudge.png"
a="${frames%-*}" b="${frames#*-}"
hashes="$(printf '%s' "$pat" | grep -o '#\+')"
for ((f = a; f <= b; f++)); do
  [ "${FAKE_MODE:-ok}" = missing ] && [ "$f" -eq "$b" ] && break
  cp "$img" "$(printf '%s%0*d%s' "${pat%%#*}" "${#hashes}" "$f" "${pat#*"$hashes"}")"
done
EOF
# the frames it copies: grey 0.5, and 0.51 (128 → 130 of 255 = 0.0078: strict fails, loose passes)
oiiotool --pattern constant:color=0.5,0.5,0.5,1 16x8 4 -d uint8 -o "$T/ok.png" \
  --pattern constant:color=0.51,0.51,0.51,1 16x8 4 -d uint8 -o "$T/nudge.png"
export MR_REFERENCE_RENDER="bash $T/fake-render" MOBRENDER="$M" MR_REFERENCES_DIR="$refs"
passed=0 failed=0
ok() { passed=$((passed + 1)); }
bad() { failed=$((failed + 1)); echo "FAILED: $*" >&2; }
# expect RC DESCRIPTION -- command…   (stdout+stderr land in out.txt)
expect() {
  local want="$1" what="$2"; shift 3
  "$@" >"$T/out.txt" 2>&1; local rc=$?
  if [ "$rc" -eq "$want" ]; then ok; else bad "$what: exit $rc, expected $want"; sed 's/^/    /' "$T/out.txt" >&2; fi
}
has() { if grep -q -- "$1" "${2:-$T/out.txt}"; then ok; else bad "'$1' not in ${2:-output}"; sed 's/^/    /' "${2:-$T/out.txt}" >&2; fi; }

out="$T/build"
expect 1 "no references yet" -- "$R" "$M" "$refs/strictcase" "$out/strictcase"
has "no reference images"
has "update-references strictcase"
# new cases get their references
FAKE_MODE=ok expect 0 "update new" -- "$U"
has "strictcase: new, re-rendering"
has "new        img.01.png"
has "new        img.02.png"
[ -f "$refs/strictcase/img.02.png" ] && [ -f "$refs/loosecase/img.01.png" ] && ok || bad "references not written"
has "commit them with a message saying why"
FAKE_MODE=ok expect 0 "passing case" -- "$R" "$M" "$refs/strictcase" "$out/strictcase"
has "PASS"
[ ! -d "$out/strictcase/report" ] && [ -f "$out/strictcase/junit.xml" ] && ok || bad "pass: report kept or no junit"
# a small change: the strict profile fails (and keeps its report), the loose one passes
FAKE_MODE=nudge expect 1 "strict fails" -- "$R" "$M" "$refs/strictcase" "$out/strictcase"
has "report: $out/strictcase/report/report.html"
[ -f "$out/strictcase/report/report.html" ] && ok || bad "failing case left no report"
has '<failure type="threshold"' "$out/strictcase/junit.xml"
FAKE_MODE=nudge expect 0 "loose passes" -- "$R" "$M" "$refs/loosecase" "$out/loosecase"
# loud failures
FAKE_MODE=crash expect 1 "crash" -- "$R" "$M" "$refs/strictcase" "$out/strictcase"
has "CRASHED (signal 11)"
FAKE_MODE=exit1 expect 1 "render error" -- "$R" "$M" "$refs/strictcase" "$out/strictcase"
has "failed with exit code 1"
has "fake: something went wrong"
FAKE_MODE=missing expect 1 "missing frame" -- "$R" "$M" "$refs/strictcase" "$out/strictcase"
has "did not write img.02.png"
# update without names: only the failing case is rewritten, the passing one is left alone
cp "$refs/loosecase/img.01.png" "$T/loose-before.png"
FAKE_MODE=nudge expect 0 "update failing" -- "$U"
has "strictcase: failing, re-rendering"
has "changed    img.01.png  colour: mean 0.00784 .* 128 px (100%) > 0"
has "loosecase: passes, left alone"
cmp -s "$refs/loosecase/img.01.png" "$T/loose-before.png" && ok || bad "passing case was rewritten"
FAKE_MODE=nudge expect 0 "now passes" -- "$R" "$M" "$refs/strictcase" "$out/strictcase"
# a named case is re-rendered even when it passes
FAKE_MODE=nudge expect 0 "update named" -- "$U" loosecase
has "loosecase: named, re-rendering"
has "changed    img.02.png"
FAKE_MODE=nudge expect 0 "update named again" -- "$U" loosecase
has "unchanged  img.01.png"
# a crashing render leaves references untouched
cp "$refs/strictcase/img.01.png" "$T/strict-before.png"
FAKE_MODE=crash expect 1 "update with crash" -- "$U" strictcase
has "render FAILED, references untouched"
cmp -s "$refs/strictcase/img.01.png" "$T/strict-before.png" && ok || bad "crash changed references"
expect 2 "unknown case" -- "$U" nosuchcase
# frames dropped from a case: stale references are removed
sed -i 's/"frames": "1-2"/"frames": "1"/' "$refs/loosecase/case.json"
FAKE_MODE=nudge expect 0 "stale frames" -- "$U" loosecase
has "removed    img.02.png"
[ ! -f "$refs/loosecase/img.02.png" ] && ok || bad "stale reference kept"
# bad case descriptions fail loudly
mkdir -p "$refs/broken"
echo '{ "scene": "x.json" }' > "$refs/broken/case.json"
expect 1 "no frames" -- "$R" "$M" "$refs/broken" "$out/broken"
has 'missing "frames"'
echo '{ "scene": "'"$T"'/scene.json", "frames": "1", "profile": "fuzzy" }' > "$refs/broken/case.json"
expect 1 "bad profile" -- "$R" "$M" "$refs/broken" "$out/broken"
has "unknown profile 'fuzzy'"
echo '{ "scene": "nowhere.json", "frames": "1" }' > "$refs/broken/case.json"
expect 1 "missing scene" -- "$R" "$M" "$refs/broken" "$out/broken"
has "scene file 'nowhere.json' does not exist"
expect 2 "runner usage" -- "$R" "$M"

echo "references.selftest: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
