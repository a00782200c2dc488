#!/usr/bin/env bash
# cli.install — `cmake --install` into a temporary prefix: the installed `mobrender turntable`
# runs from another folder and finds its data (default scene, pack) from its prefix, a missing
# data folder is named in the error, and README.md's C example compiles against the installed
# pkg-config file and renders a vanilla entity through the library (skipped without
# ../shared/vanilla). Not in the sanitizer build (the example is not instrumented).
. "$(dirname "${BASH_SOURCE[0]}")/lib/checks.sh"
bin="$1" src="$2" shared="$3"
build="$(dirname "$bin")"
prefix="$tmp/prefix"

cmake --install "$build" --prefix "$prefix" >"$tmp/install.log" 2>&1 && ok || { bad "cmake --install"; cat "$tmp/install.log"; }
for f in bin/mobrender include/mobrender.h share/mobrender/default.json; do
  [ -f "$prefix/$f" ] && ok || bad "installed $f is missing"
done
pc="$(find "$prefix" -name mobrender.pc | head -1)"
[ -n "$pc" ] && ok || bad "no mobrender.pc installed"
libdir="$(dirname "$(dirname "$pc")")"
[ -f "$libdir/libmobrender.a" ] && ok || bad "no static library in $libdir"
ls "$libdir"/libmobrender.so* >/dev/null 2>&1 && ok || bad "no shared library in $libdir"

# the installed binary, run from elsewhere, finds its data and its image module from its prefix
mkdir -p "$tmp/elsewhere"
cd "$tmp/elsewhere" || exit 1
env -u MOBRENDER_DATA "$prefix/bin/mobrender" --quiet turntable --frames 1 --size 64x64 --spp 1 -o one.png >"$tmp/tt.log" 2>&1
rc=$?
[ $rc = 0 ] && [ -s one.0000.png ] && ok || { bad "installed turntable (exit $rc)"; cat "$tmp/tt.log"; }
# a copied binary without data: the error names both ways to fix it
mkdir -p "$tmp/lonely/bin" && cp "$prefix/bin/mobrender" "$tmp/lonely/bin/"
env -u MOBRENDER_DATA "$tmp/lonely/bin/mobrender" --quiet turntable --frames 1 --size 16x16 -o x.png >"$tmp/lonely.log" 2>&1
rc=$?
[ $rc = 3 ] && grep -q "MOBRENDER_DATA" "$tmp/lonely.log" && grep -q "share/mobrender" "$tmp/lonely.log" && ok ||
  { bad "copied binary without data (exit $rc)"; cat "$tmp/lonely.log"; }
MOBRENDER_DATA="$prefix/share/mobrender" "$tmp/lonely/bin/mobrender" --quiet turntable --frames 1 --size 16x16 --spp 1 \
  -o y.png >"$tmp/env.log" 2>&1 && [ -s y.0000.png ] && ok || { bad "MOBRENDER_DATA override"; cat "$tmp/env.log"; }

# README's example against the installed pkg-config file
sed -n '/<!-- example:begin -->/,/<!-- example:end -->/p' "$src/README.md" | sed '1,2d;$d' | sed '$d' >"$tmp/example.c"
grep -q "mr_job_render" "$tmp/example.c" && ok || bad "README example not found"
export PKG_CONFIG_PATH="$libdir/pkgconfig"
# shellcheck disable=SC2046
cc -std=c11 -Wall -Werror "$tmp/example.c" $(pkg-config --cflags --libs mobrender) -o "$tmp/example" >"$tmp/cc.log" 2>&1 &&
  ok || { bad "README example does not compile"; cat "$tmp/cc.log"; }
vanilla="$shared/vanilla/resource_pack"
if [ -d "$vanilla" ]; then
  LD_LIBRARY_PATH="$libdir" "$tmp/example" "$vanilla" minecraft:pig "$tmp/pig.png" >"$tmp/ex.out" 2>"$tmp/ex.err"
  rc=$?
  [ $rc = 0 ] && [ -s "$tmp/pig.png" ] && grep -Eq '^[1-9][0-9]* posed quads$' "$tmp/ex.out" && ok ||
    { bad "README example on the vanilla pig (exit $rc)"; cat "$tmp/ex.out" "$tmp/ex.err"; }
  # the static library too, with the shared libraries of its dependencies (docs/library.md)
  # shellcheck disable=SC2046
  cc -std=c11 "$tmp/example.c" -o "$tmp/example_static" $(pkg-config --cflags mobrender) "$libdir/libmobrender.a" \
    $(pkg-config --libs libcjson stb OpenImageIO OpenColorIO libavformat libavcodec libavfilter libswscale libavutil) \
    -lembree3 -lstdc++ -lpthread -lm >"$tmp/ccs.log" 2>&1 &&
    "$tmp/example_static" "$vanilla" minecraft:cow "$tmp/cow.png" >/dev/null 2>&1 && [ -s "$tmp/cow.png" ] && ok ||
    { bad "static library example"; cat "$tmp/ccs.log"; }
else
  echo "SKIP the vanilla example: $vanilla is absent"
fi
checks_summary cli.install
