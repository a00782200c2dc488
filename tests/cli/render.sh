#!/usr/bin/env bash
# cli.render — mobrender render / turntable / export end to end on the project's own scenes:
# bad input exits 3 and writes nothing; thread count, frame subsets and shards never change
# the pixels; the default turntable and the OBJ export produce their files.
#   $1 mobrender binary, $2 source dir, $3 shared dir
set -u
bin="$(readlink -f "$1")"; src="$(readlink -f "$2")"
work="$(mktemp -d)"; trap 'chmod -R u+w "$work"; rm -rf "$work"' EXIT
cd "$work"
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
expect_rc() { # expected-rc description command...
  local want="$1" what="$2"; shift 2
  "$@" >out.log 2>&1; local rc=$?
  if [ "$rc" = "$want" ]; then ok "$what (exit $rc)"; else bad "$what: exit $rc, expected $want"; cat out.log; fi
}
scene="$src/scenes/zoo/crate.json"
[ -f "$scene" ] || { echo "SKIP: $scene missing"; exit 77; }
small=(--size 48x36 --spp 4 --look path)

# ---- bad input: exit 3, and no file at all in the output folder
mkdir o
expect_rc 3 "impossible size" "$bin" render "$scene" --size 0x36 -o o/a.####.png
expect_rc 3 "huge size" "$bin" render "$scene" --size 99999x36 -o o/a.####.png
expect_rc 3 "spp 0" "$bin" render "$scene" --size 48x36 --spp 0 -o o/a.####.png
echo "not an image" > fake.exr
expect_rc 3 "env map that is not an image" "$bin" render "$scene" "${small[@]}" --env fake.exr -o o/a.####.png
expect_rc 3 "missing scene file" "$bin" render nope.json -o o/a.####.png
expect_rc 3 "bad --frames list" "$bin" render "$scene" --frames 1-x -o o/a.####.png
mkdir ro; chmod 555 ro
if [ "$(id -u)" != 0 ]; then
  expect_rc 3 "unwritable output folder" "$bin" render "$scene" "${small[@]}" -o ro/a.####.png
  [ -z "$(ls -A ro)" ] && ok "nothing written into the unwritable folder" || bad "files in ro/"
fi
echo file > notadir
expect_rc 3 "output folder below a regular file" "$bin" render "$scene" "${small[@]}" -o notadir/sub/a.####.png
[ -z "$(ls -A o)" ] && ok "no partial files after bad input" || { bad "files left: $(ls o)"; }

# ---- determinism: 1 vs 3 threads, frame alone vs in a sequence, shards vs one run
"$bin" --quiet render "$scene" "${small[@]}" --frames 5-7 --threads 1 -o t1/c.####.exr || bad "render t1"
"$bin" --quiet render "$scene" "${small[@]}" --frames 5-7 --threads 3 -o t3/c.####.exr || bad "render t3"
"$bin" --quiet render "$scene" "${small[@]}" --frames 7 --threads 2 -o alone/c.####.exr || bad "render alone"
"$bin" --quiet render "$scene" "${small[@]}" --frames 5-7 --shard 0/2 -o shard/c.####.exr || bad "shard 0"
"$bin" --quiet render "$scene" "${small[@]}" --frames 5-7 --shard 1/2 -o shard/c.####.exr || bad "shard 1"
same() { # identical pixels in every channel and layer (headers carry a wall-clock DateTime)
  idiff -q -fail 0 -failpercent 0 -a "$1" "$2" >/dev/null 2>&1
}
if command -v idiff >/dev/null; then
  for f in 5 6 7; do same t1/c.000$f.exr t3/c.000$f.exr && ok "frame $f: 1 thread = 3 threads" || bad "frame $f differs between thread counts"; done
  same t1/c.0007.exr alone/c.0007.exr && ok "frame 7 alone = frame 7 of 5-7" || bad "frame 7 alone differs"
  for f in 5 6 7; do same t1/c.000$f.exr shard/c.000$f.exr && ok "frame $f: shards = one run" || bad "shard frame $f differs"; done
  "$bin" --quiet render "$scene" "${small[@]}" --frames 7 --seed 9 -o seed/c.####.exr || bad "render seed"
  same t1/c.0007.exr seed/c.0007.exr && bad "another seed gives the same image" || ok "another seed changes the image"
else
  echo "note: idiff missing, pixel comparisons skipped"
fi
[ "$(ls shard | wc -l)" = 3 ] && ok "shards wrote 3 frames" || bad "shards wrote $(ls shard)"

# ---- the default turntable (via MOBRENDER_DATA) and looks
MOBRENDER_DATA="$src/scenes" "$bin" --quiet turntable --frames 3 --size 64x48 --spp 2 -o tt/pup.####.png && \
  [ -f tt/pup.0000.png ] && [ -f tt/pup.0002.png ] && ok "turntable: 3 frames" || bad "turntable"
for look in game normal id; do
  "$bin" --quiet render "$scene" --size 32x24 --look "$look" --frames 0 -o "looks/$look.####.png" && [ -f "looks/$look.0000.png" ] \
    && ok "look $look" || bad "look $look"
done
# ---- export
"$bin" --quiet export "$scene" --frame 3 -o ex/posed.obj && [ -f ex/posed.obj ] && [ -f ex/posed.mtl ] && \
  grep -q '^v ' ex/posed.obj && grep -q '^f ' ex/posed.obj && ok "export OBJ + MTL" || bad "export"
"$bin" --quiet export "$scene" --frame 3 -o ex/posed.txt >/dev/null 2>&1; [ $? != 0 ] && ok "export refuses a non-.obj name" || bad "export .txt accepted"
"$bin" render --help | grep -q -- "--shard" && ok "render --help" || bad "render --help"
"$bin" turntable --help >/dev/null && "$bin" export --help >/dev/null && ok "turntable/export --help" || bad "help"
exit $fail
