#!/usr/bin/env bash
# cli.args — careless and hostile command lines (docs/cli.md): every refused option is named in
# one message (no getopt duplicate), values that used to be taken silently (--spp -1, --set
# query.x=nan, ' 32x24') are refused, bad output names and unwritable folders exit 3 before any
# work and create nothing, a pose that would simulate 10^9 frames is refused instead of hanging,
# scene pack lists of any length, pose with a pack-less scene, and diff's missing-input messages.
#   usage: args.sh MOBRENDER SOURCE_DIR SHARED_DIR
set -u
bin="$(readlink -f "$1")"; src="$(readlink -f "$2")"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
pass=0; fail=0
out="" rc=0
run() { out="$(timeout 20 "$@" 2>&1)"; rc=$?; }
expect() { # expect NAME RC PATTERN... ; a pattern starting with ! must NOT match
  local name="$1" want="$2"; shift 2
  if [ "$rc" -ne "$want" ]; then
    echo "FAIL $name: exit $rc, expected $want"; echo "$out" | head -8; fail=$((fail+1)); return
  fi
  local pat
  for pat in "$@"; do
    if [ "${pat:0:1}" = "!" ]; then
      if grep -qE -- "${pat:1}" <<<"$out"; then
        echo "FAIL $name: output has /${pat:1}/"; echo "$out" | head -8; fail=$((fail+1)); return
      fi
    elif ! grep -qE -- "$pat" <<<"$out"; then
      echo "FAIL $name: output lacks /$pat/"; echo "$out" | head -8; fail=$((fail+1)); return
    fi
  done
  pass=$((pass+1))
}
nothing_in() { # nothing_in NAME DIR: DIR does not exist or is empty
  if [ -e "$2" ] && [ -n "$(ls -A "$2")" ]; then echo "FAIL $1: $2 holds $(ls -A "$2")"; fail=$((fail+1)); else pass=$((pass+1)); fi
}
scene="$src/scenes/zoo/crate.json"
zoo="$src/scenes/packs/zoo"
[ -f "$scene" ] || { echo "SKIP: $scene missing"; exit 77; }
g=(--size 24x16 --look game)

# ---- option errors name the option, once
run "$bin" render "$scene" --spp
expect "missing value" 2 "^mobrender render: option '--spp' needs a value$" '!unknown option|requires an argument'
run "$bin" render "$scene" -o
expect "missing value (short)" 2 "option '-o' needs a value" '!unknown option|requires an argument'
run "$bin" render "$scene" --bogus
expect "unknown option" 2 "^mobrender render: unknown option '--bogus'$" '!unrecognized'
run "$bin" turntable --s 3
expect "ambiguous option" 2 "option '--s' is ambiguous"
run "$bin" render "$scene" --no-ground=1
expect "value for a flag" 2 "option '--no-ground' takes no value"
run "$bin" pose --pack "$zoo" --entity
expect "pose missing value" 2 "option '--entity' needs a value" '!unknown option$|requires an argument'
run "$bin" pose --pack "$zoo" --entity mobrender:pup --json=1
expect "pose flag value" 2 "option '--json' takes no value"
run "$bin" eval 1 --set
expect "eval missing value" 2 "option '--set' needs a value" '!requires an argument'
run "$bin" eval -1
expect "eval negative expression" 2 "unknown option '-1': an expression starting with '-' goes after '--'" '!invalid option'
run "$bin" eval -- -1
expect "eval -- -1" 0 '^-1$'

# ---- values that used to be taken silently
mkdir o
run "$bin" render "$scene" --size 24x16 --spp -1 --look path -o o/a.#.png
expect "--spp -1 (was: the scene's spp)" 3 'samples per pixel -1 is impossible'
run "$bin" render "$scene" --size 24x16 --spp 2 --max-depth -1 --look path -o o/a.#.png
expect "--max-depth -1 (was: the scene's)" 3 'max depth -1 is impossible'
for v in nan inf -inf 1e40 ' 1' '1 ' 0x; do
  run "$bin" render "$scene" "${g[@]}" --set "query.variant=$v" -o o/a.#.png
  expect "--set query.variant='$v'" 2 "--set expects query.NAME=NUMBER"
done
run "$bin" pose --pack "$zoo" --entity mobrender:pup --set query.modified_move_speed=nan
expect "pose --set nan" 2 "--set expects"
run "$bin" pose --pack "$zoo" --entity mobrender:pup --set query.modified_move_speed=-.5 --set "v.x='a b'"
expect "pose --set -.5 and a string" 0 'mobrender:pup'
run "$bin" render "$scene" --size ' 24x16' --look game -o o/a.#.png
expect "--size with a blank" 2 "--size expects WxH"
run "$bin" render "$scene" "${g[@]}" --shard ' 0/2' -o o/a.#.png
expect "--shard with a blank" 2 "--shard expects K/N"
run "$bin" render "$scene" "${g[@]}" --entity nobody -o o/a.#.png
expect "--entity not in the scene" 3 "crate.json: error: no entity named 'nobody' in the scene"
nothing_in "no image after refused values" o
# with a scene and --pack, --entity still picks a scene entity by name (it was taken as an identifier)
run "$bin" --quiet render "$scene" --pack "$zoo" --entity open "${g[@]}" -o o/open.png
expect "scene + --pack + --entity NAME" 0
[ -f o/open.png ] && pass=$((pass+1)) || { echo "FAIL scene + --pack + --entity NAME: no image"; fail=$((fail+1)); }
rm -f o/open.png

# ---- output names and folders: refused before any work, nothing created
run "$bin" render "$scene" "${g[@]}" -o o/sub/a.#.jpg
expect "jpg output" 3 "use a .png or .exr name"
[ ! -e o/sub ] && pass=$((pass+1)) || { echo "FAIL a refused name created o/sub"; fail=$((fail+1)); }
run "$bin" export "$scene" -o o/sub/x.txt
expect "export .txt" 3 "use a FILE.obj name"
[ ! -e o/sub ] && pass=$((pass+1)) || { echo "FAIL export: a refused name created o/sub"; fail=$((fail+1)); }
long="$(printf 'n%.0s' $(seq 300))"
run "$bin" render "$scene" "${g[@]}" -o "o/$long.png"
expect "a file name over NAME_MAX" 3 'the file name is too long \(304 characters; at most 223\)' '!^frame 0'
mkdir o/taken.png
run "$bin" render "$scene" "${g[@]}" -o o/taken.png
expect "output name is a folder" 3 'o/taken.png: error: the output is an existing folder' '!^frame 0'
rmdir o/taken.png
run "$bin" render "$scene" "${g[@]}" -o /proc/mobrender-test.#.png
expect "unwritable folder (also as root)" 3 "the output folder cannot be created or written" '!^frame 0'
run "$bin" export "$scene" --frame 1 -o /proc/mobrender-test.obj
expect "export into an unwritable folder" 3 "the output folder cannot be created or written" '!exported'
run "$bin" --quiet export "$scene" --frame 3 -o 'o/posed.####.obj'
expect "export -o with #" 0
[ -f o/posed.0003.obj ] && [ -f o/posed.0003.mtl ] && pass=$((pass+1)) || { echo "FAIL export -o with #: $(ls o)"; fail=$((fail+1)); }
rm -f o/posed*
run "$bin" --quiet render "$scene" "${g[@]}" --frames 0-1 -o 'o/f####/x.png'
expect "# in a folder name" 0
[ -f o/f0000/x.png ] && [ -f o/f0001/x.png ] && pass=$((pass+1)) || { echo "FAIL # in a folder name: $(find o)"; fail=$((fail+1)); }
ls -A o/f0000 | grep -q probe && { echo "FAIL probe file left behind"; fail=$((fail+1)); } || pass=$((pass+1))

# ---- every output of a scene is written ("output", then "outputs"; only the first was), each EXR
# with its own AOV layers; -o replaces them all
cat > outs.json <<JSON
{ "packs": ["$zoo"], "entity": "mobrender:crate", "render": { "width": 24, "height": 16, "look": "game", "frames": [0, 1] },
  "output": "o/outs/one.####.png",
  "outputs": [ { "pattern": "o/outs/two.####.exr", "aovs": ["depth"] }, { "pattern": "o/outs/three.####.exr", "aovs": ["albedo"] } ] }
JSON
run "$bin" render outs.json
expect "three outputs" 0 'frame 1 \(2/2\): o/outs/one.0001.png \(\+2 more\)'
got="$(cd o/outs 2>/dev/null && ls | tr '\n' ' ')"
[ "$got" = "one.0000.png one.0001.png three.0000.exr three.0001.exr two.0000.exr two.0001.exr " ] && pass=$((pass+1)) \
  || { echo "FAIL three outputs: wrote '$got'"; fail=$((fail+1)); }
if command -v oiiotool >/dev/null; then
  oiiotool --info -v o/outs/two.0000.exr | grep -q 'depth.Z' && ! oiiotool --info -v o/outs/two.0000.exr | grep -q albedo \
    && oiiotool --info -v o/outs/three.0000.exr | grep -q 'albedo.R' && ! oiiotool --info -v o/outs/three.0000.exr | grep -q depth \
    && pass=$((pass+1)) || { echo "FAIL each EXR holds its own AOVs only"; fail=$((fail+1)); }
fi
rm -rf o/outs
run "$bin" --quiet render outs.json -o o/outs/only.####.png
got="$(cd o/outs 2>/dev/null && ls | tr '\n' ' ')"
[ "$got" = "only.0000.png only.0001.png " ] && pass=$((pass+1)) || { echo "FAIL -o replaces the outputs: wrote '$got'"; fail=$((fail+1)); }

# ---- pose: a frame too far to simulate is refused at once (was: 10^9 frames, a hang)
run "$bin" pose --pack "$zoo" --entity mobrender:pup --time 1000000 --fps 1000
expect "pose --time x --fps too far" 2 "is frame 1000000000; at most frame 10000000"

# ---- scene pack lists: any length (render dropped packs after 64, pose overflowed its array)
mkdir -p empty
{ printf '{ "packs": ['; for i in $(seq 70); do printf '"%s", ' "$work/empty"; done
  printf '"%s"], "entity": "mobrender:crate" }' "$zoo"; } > manypacks.json
run "$bin" --quiet render manypacks.json "${g[@]}" -o o/m.#.png
expect "render: 71 packs, the entity in the last" 0
[ -f o/m.0.png ] && pass=$((pass+1)) || { echo "FAIL 71 packs: no image"; fail=$((fail+1)); }
run "$bin" pose manypacks.json
expect "pose: 71 packs" 0 '^mobrender:crate  frame 0'
# a scene without packs: pose said nothing and exited 3; --pack adds packs as for render
echo '{ "entity": "mobrender:crate" }' > nopack.json
run "$bin" pose nopack.json
expect "pose: scene without packs" 3 'nopack.json: error: no resource pack: give --pack DIR'
run "$bin" pose nopack.json --pack "$zoo"
expect "pose: scene + --pack" 0 '^mobrender:crate  frame 0'

# ---- the note about unused pack diagnostics names each entity once (two of the same said it twice)
fx="$src/tests/cli/data/unused_pack"
echo "{ \"packs\": [\"$fx\"], \"entities\": [\"test:clean\", { \"entity\": \"test:clean\", \"position\": [1, 0, 0] }] }" > twins.json
run "$bin" render twins.json "${g[@]}" -o o/twins.png
expect "two of one entity" 0 'in pack files not used by test:clean; `mobrender info`' '!test:clean, test:clean'

# ---- eval --bench with no cases (read past its one-element arrays)
: > none.jsonl
run "$bin" eval --bench none.jsonl --runs 1
expect "eval --bench empty" 3 'no cases to time'

# ---- diff: inputs missing
"$bin" --quiet render "$scene" "${g[@]}" -o ref.0000.png
cp ref.0000.png new.0000.png
run "$bin" diff 'new.####.png' 'ref.####.png' --frames 0-1
expect "diff: a frame on neither side" 1 'missing on both sides' 'no such file \(new image nor reference\)' '!both images is missing'
# --diff-image FOLDER/ for one pair: the folder gets NAME.diff.png (it was taken as a file name: error)
run "$bin" diff new.0000.png ref.0000.png --diff-image heat/
expect "diff --diff-image DIR/ for one pair" 0 '!error'
[ -f heat/new.0000.diff.png ] && pass=$((pass+1)) || { echo "FAIL --diff-image heat/: $(ls heat 2>&1)"; fail=$((fail+1)); }
run "$bin" diff nowhere/ .
expect "diff: a folder that does not exist" 3 '^nowhere/: error: no such folder \[E6001\]$' '!UNREADABLE'

# ---- output lost on stdout is a failure for the top-level --help / --version too (they exited 0)
if [ -w /dev/full ]; then
  for a in --help --version "help diff"; do
    # shellcheck disable=SC2086
    "$bin" $a > /dev/full 2> err.txt; rc=$?; out="$(cat err.txt)"
    expect "$a > /dev/full" 4 'error writing standard output'
  done
fi

# ---- a FIFO given as an image blocked for ever (no writer); now it is refused at once
mkfifo pipe.png
run "$bin" diff pipe.png ref.0000.png
expect "diff: a FIFO" 3 'pipe.png: error: cannot read image: pipe.png: not a regular file \(a FIFO\)'
run "$bin" render "$scene" --size 16x16 --env pipe.png -o o/env.png
expect "render --env FIFO" 3 'pipe.png: error: environment map is not a regular file'

echo "cli.args: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
