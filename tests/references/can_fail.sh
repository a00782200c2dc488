#!/usr/bin/env bash
# tests/references/can_fail.sh — proves the real reference cases can fail: each run renders a
# case with the real mobrender plus one deliberate change (an extra render argument appended
# through the runner's test-only MR_REFERENCE_RENDER hook) and expects the case to FAIL with a
# report. A suite that passes whatever the renderer does would be worthless.
#   usage: can_fail.sh MOBRENDER SOURCE_DIR
set -u
M="$1" SRC="$2"
refs="$SRC/tests/references"
T="$(mktemp -d "${TMPDIR:-/tmp}/mr-refs-canfail.XXXXXX")"
trap 'rm -rf "$T"' EXIT
cat > "$T/wrap" <<'EOF'
#!/usr/bin/env bash
# the real renderer with $BREAK_ARGS appended, and the scene replaced by $BREAK_SCENE if set
args=("$@")
[ -n "${BREAK_SCENE:-}" ] && args[1]="$BREAK_SCENE"
exec "$REAL_MOBRENDER" "${args[@]}" $BREAK_ARGS
EOF
export REAL_MOBRENDER="$M" MR_REFERENCE_RENDER="bash $T/wrap"
passed=0 failed=0
# case | extra render arguments | what the change stands for
while IFS='|' read -r case args why; do
  [ -f "$refs/$case/case.json" ] || { echo "skip $case (no such case)"; continue; }
  BREAK_ARGS="$args" bash "$SRC/scripts/run-reference-case" "$M" "$refs/$case" "$T/$case" >"$T/$case.log" 2>&1
  rc=$?
  if [ "$rc" -ne 0 ] && grep -q "FAILED (diff exit 1)" "$T/$case.log" && [ -f "$T/$case/report/report.html" ]; then
    passed=$((passed + 1)); echo "ok: $case fails with $args ($why)"
  else
    failed=$((failed + 1)); echo "FAILED: $case did not fail on: $args ($why), exit $rc" >&2
    sed 's/^/    /' "$T/$case.log" >&2
  fi
done <<'EOF'
crate_game|--set query.variant=2|a render-controller query picks other geometry
axis_rig_game|--look albedo|the game look's shading is lost
uv_probe_game|--size 160x128 --look normal|UV-mapped texture replaced by normals
lantern_path|--exposure 0.5|path-traced brightness off by 0.5 stop
pup_turntable|--seed 8|another sampling pattern at 16 spp is beyond the loose profile
EOF
# The renderer's test-only switch (issue 7): the box-UV mirror rule applied backwards
# ("render": {"test_flip_mirror": true}, docs/scene-format.md) must fail the UV case.
if grep -q scn_pack_open_ex "$SRC/src/cli/cmd_render.c" 2>/dev/null; then
  sed -e "s#\"\.\./packs/zoo\"#\"$SRC/scenes/packs/zoo\"#" -e 's#"render": {#"render": { "test_flip_mirror": true,#' \
    "$SRC/scenes/zoo/uv_probe.json" > "$T/uv_probe_flipped.json"
  BREAK_SCENE="$T/uv_probe_flipped.json" BREAK_ARGS="" \
    bash "$SRC/scripts/run-reference-case" "$M" "$refs/uv_probe_game" "$T/mirror" >"$T/mirror.log" 2>&1
  if grep -q "FAILED (diff exit 1)" "$T/mirror.log"; then
    passed=$((passed + 1)); echo "ok: uv_probe_game fails with test_flip_mirror (box-UV mirror rule inverted)"
  else
    failed=$((failed + 1)); echo "FAILED: uv_probe_game did not fail with test_flip_mirror" >&2
    sed 's/^/    /' "$T/mirror.log" >&2
  fi
else
  echo "pending: cmd_render.c does not pass render.test_flip_mirror to the pack yet (scn_pack_open_ex)"
fi
echo "references.can_fail: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
