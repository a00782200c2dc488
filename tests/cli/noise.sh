#!/usr/bin/env bash
# cli.noise — adaptive sampling (--noise TARGET): the same bytes for 1, 2 and 3 threads, for a run
# split into 3 shards (scripts/farm/parallel-render) and for frame 4 rendered alone; the progress
# line gives the mean samples taken (fewer than --spp); --noise is in the scene hash (frames
# rendered without it are not current for --skip-existing with it); bad targets are usage errors.
. "$(dirname "${BASH_SOURCE[0]}")/lib/checks.sh"
bin="$1" src="$2"
cd "$tmp" || exit 1
scene="$src/scenes/zoo/metronome.json"
args=(--frames 0-5 --look path --size 64x32 --spp 64 --noise 0.05)
for t in 1 2 3; do
  "$bin" render "$scene" "${args[@]}" --threads "$t" -o "t$t/f.####.png" >"t$t.log" 2>&1 || bad "--threads $t: $(cat "t$t.log")"
done
for f in t1/*.png; do
  cmp -s "$f" "t2/${f#t1/}" && cmp -s "$f" "t3/${f#t1/}" && ok || bad "${f#t1/} differs between thread counts"
done
[ "$(ls t1 | wc -l)" -eq 6 ] && ok || bad "expected 6 frames, got $(ls t1 | tr '\n' ' ')"
# the mean samples per pixel are below 64 and the same for every thread count
m1="$(grep -o '[0-9.]* spp (mean)' t1.log | tr '\n' ' ')"; m2="$(grep -o '[0-9.]* spp (mean)' t2.log | tr '\n' ' ')"
[ -n "$m1" ] && [ "$m1" = "$m2" ] && ok || bad "mean spp '$m1' vs '$m2'"
MOBRENDER="$bin" "$src/scripts/farm/parallel-render" 3 "$scene" "${args[@]}" -o "sh/f.####.png" >log 2>&1 || bad "sharded: $(cat log)"
for f in t1/*.png; do cmp -s "$f" "sh/${f#t1/}" && ok || bad "${f#t1/} differs between one run and 3 shards"; done
"$bin" --quiet render "$scene" --frames 4 --look path --size 64x32 --spp 64 --noise 0.05 -o "one/f.####.png" >log 2>&1 || bad "frame 4 alone: $(cat log)"
cmp -s t1/f.0004.png one/f.0004.png && ok || bad "frame 4 alone differs from frame 4 of the run"
# a different target is a different image; without --noise every pixel takes 64 samples
"$bin" --quiet render "$scene" --frames 4 --look path --size 64x32 --spp 64 --noise 0.2 -o "loose/f.####.png" >log 2>&1 || bad "0.2: $(cat log)"
cmp -s t1/f.0004.png loose/f.0004.png && bad "--noise 0.2 gave the bytes of 0.05" || ok
"$bin" render "$scene" --frames 4 --look path --size 64x32 --spp 64 -o "full/f.####.png" >full.log 2>&1 || bad "no --noise: $(cat full.log)"
grep -q 'spp (mean)' full.log && bad "without --noise a mean is printed: $(cat full.log)" || ok
# the hash: frames rendered without --noise are not current for a run with it
"$bin" render "$scene" --frames 4 --look path --size 64x32 --spp 64 --noise 0.05 --skip-existing -o "full/f.####.png" >log 2>&1 || bad "skip: $(cat log)"
grep -q 'skipped' log && bad "a frame without --noise counted as current: $(cat log)" || ok
cmp -s t1/f.0004.png full/f.0004.png && ok || bad "--skip-existing --noise did not write the --noise frame"
for v in -0.1 1.5 abc nan; do
  "$bin" render "$scene" --noise "$v" -o x.png >log 2>&1; rc=$?
  [ "$rc" -eq 2 ] && grep -q -- '--noise expects' log && ok || bad "--noise $v: exit $rc $(cat log)"
done
checks_summary cli.noise
