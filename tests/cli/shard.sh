#!/usr/bin/env bash
# Farm determinism: a frame sequence rendered as 3 shards (scripts/farm/parallel-render) is
# byte-identical to the same sequence rendered in one run, for the noise-free game look and for the
# path tracer; and --shard selects exactly the frames K mod N.
#   usage: shard.sh MOBRENDER SOURCE_DIR SHARED_DIR
set -u
bin="$1"; src="$2"
pass=0; fail=0
ok()  { pass=$((pass+1)); }
bad() { echo "FAIL $*"; fail=$((fail+1)); }
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
scene="$src/scenes/zoo/metronome.json"
for look in game path; do
  args=(--look "$look" --frames 0-6 --size 64x32 --spp 4)
  "$bin" --quiet render "$scene" "${args[@]}" -o "$work/one/$look.####.png" || bad "single run ($look)"
  MOBRENDER="$bin" "$src/scripts/farm/parallel-render" 3 "$scene" "${args[@]}" -o "$work/sharded/$look.####.png" \
    || bad "sharded run ($look)"
  n1=$(ls "$work/one" | grep -c "^$look\.") ; n2=$(ls "$work/sharded" | grep -c "^$look\.")
  [ "$n1" -eq 7 ] && [ "$n2" -eq 7 ] && ok || bad "$look: expected 7 frames, got $n1 and $n2"
  for f in "$work/one/$look".*.png; do
    cmp -s "$f" "$work/sharded/$(basename "$f")" && ok || bad "$look: $(basename "$f") differs between single and sharded runs"
  done
done
# shard 1/3 of frames 0-6 is exactly frames 1 and 4
"$bin" --quiet render "$scene" --look game --frames 0-6 --size 32x16 --shard 1/3 -o "$work/s13/f.####.png" || bad "--shard 1/3"
got="$(cd "$work/s13" && ls | tr '\n' ' ')"
[ "$got" = "f.0001.png f.0004.png " ] && ok || bad "--shard 1/3 wrote '$got'"
"$bin" render "$scene" --shard 3/3 -o "$work/x.png" >/dev/null 2>&1; rc=$?
[ "$rc" -eq 2 ] && ok || bad "--shard 3/3 should be a usage error (exit $rc)"
echo "shard: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
