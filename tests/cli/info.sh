#!/usr/bin/env bash
# `mobrender info`: help and usage errors, the project's zoo pack (zero warnings), one entity's
# bone tree, textures and references, unknown entities and packs, and the vanilla pack (skipped
# when ../shared is absent): counts, zero errors, --strict turning its warnings into errors.
#   usage: info.sh MOBRENDER SOURCE_DIR SHARED_DIR
set -u
bin="$1" src="$2" shared="$3"
pass=0; fail=0
check() { # check NAME EXPECTED_RC PATTERN -- command…   (PATTERN searched in stdout+stderr)
  local name="$1" want="$2" pat="$3"; shift 4
  local out rc
  out="$("$@" 2>&1)"; rc=$?
  if [ "$rc" -ne "$want" ]; then
    echo "FAIL $name: exit $rc, expected $want"; echo "$out" | head -8; fail=$((fail+1)); return
  fi
  if [ -n "$pat" ] && ! grep -qE -- "$pat" <<<"$out"; then
    echo "FAIL $name: output lacks /$pat/"; echo "$out" | head -8; fail=$((fail+1)); return
  fi
  pass=$((pass+1))
}
zoo="$src/scenes/packs/zoo"
fx="$src/tests/scene/data/packs"
check "--help"              0 '^usage: mobrender info'                 -- "$bin" info --help
check "no pack"             2 "mobrender info: no pack given"          -- "$bin" info
check "missing argument"    2 "mobrender info: option '--pack' needs an argument" -- "$bin" info --pack
check "stray argument"      2 "unexpected argument 'extra'"            -- "$bin" info --pack "$zoo" extra
check "no such pack"        3 "cannot open the pack folder"            -- "$bin" info --pack "$src/no/such/pack"
check "zoo counts"          0 '^client entities: 7$'                   -- "$bin" info --pack "$zoo"
check "zoo lists"           0 '^  mobrender:pup  \(entity/pup.entity.json\)$' -- "$bin" info --pack "$zoo"
check "zoo no warnings"     0 'diagnostics: [0-9]+ notes?, 0 warnings, 0 errors' -- "$bin" info --pack "$zoo" --brief
check "zoo strict"          0 ''                                       -- "$bin" --strict info --pack "$zoo" --brief
check "entity bone tree"    0 '^          head  pivot \[0, 12, -6\]  2 cubes$' -- "$bin" info --pack "$zoo" --entity mobrender:pup
check "entity texture"      0 'default: textures/entity/pup -> .*/pup.png \(64x64\)' -- "$bin" info --pack "$zoo" --entity mobrender:pup
check "entity root list"    0 '^    walk  weight query.modified_move_speed$' -- "$bin" info --pack "$zoo" --entity MOBRENDER:PUP
check "unknown entity"      3 "no client entity or attachable 'mobrender:nobody'" -- "$bin" info --pack "$zoo" --entity mobrender:nobody
# fixture stack: base + addon, the addon's engine version selects the 1.20.0 definition
check "stack override"      3 'file: entity/thing.future.json'         -- "$bin" info --pack "$fx/base" --pack "$fx/addon" --entity test:thing
check "stack escape error"  3 'leaves the pack .*\[E3012\]'            -- "$bin" info --pack "$fx/base" --pack "$fx/addon"
check "texture placeholder" 3 'escape: \.\./addon/textures/thing -> MISSING \(placeholder\)' -- "$bin" info --pack "$fx/base" --entity test:legacy
check "huge png refused"    3 'huge.png: error: image is 100000x100000.*\[E3402\]' -- "$bin" info --pack "$fx/base" --entity test:legacy
check "inheritance"         0 'geometry.woolly  \(models/base.json, 3 bones, 5 cubes\)' -- "$bin" info --pack "$fx/inherit"
vanilla="$shared/vanilla/resource_pack"
if [ -d "$vanilla" ]; then
  check "vanilla counts"    0 '^client entities: 130$'                 -- "$bin" info --pack "$vanilla" --brief
  check "vanilla no errors" 0 'diagnostics: [0-9]+ notes, [0-9]+ warnings, 0 errors' -- "$bin" info --pack "$vanilla" --brief
  check "vanilla strict"    3 'error: '                                -- "$bin" --strict info --pack "$vanilla" --brief
  check "vanilla pig"       0 "default: geometry.pig.v3 \\(models/entity/pig.v3.geo.json"            -- "$bin" info --pack "$vanilla" --entity minecraft:pig
  check "vanilla sheep wool" 0 'default: geometry.sheep.v1.8 .* 6 bones, 12 cubes' -- "$bin" info --pack "$vanilla" --entity minecraft:sheep
else
  echo "SKIP vanilla part: $vanilla not found"
fi
echo "info: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
