#!/usr/bin/env bash
# cli.isa — the code paths of CPUs without AVX-512. Embree picks its kernels by the CPU; on AVX2
# and SSE4.2 it splits mobrender's 16-wide camera packets, and its check of the inactive lanes'
# garbage aborted every path render there ("Assertion `all(valid, ray.valid())' failed") while this
# AVX-512 machine never showed it. MR_EMBREE_CONFIG=isa=… forces those kernels here: the default
# scene, a zoo scene with the path and the game look must render (exit 0) under each, and give the
# image of the machine's own kernels: at most 1 % of the pixels more than 1/255 apart (the kernels
# round differently where a ray grazes an edge: 3 of 2048 pixels of the metronome differ).
# mobrender's own render kernels exist for baseline x86-64 and x86-64-v3 (src/raytrace/isa/):
# MR_RT_ISA=baseline must give the bytes of the kernels chosen by the CPU, and an unknown or
# impossible MR_RT_ISA a warning (E5009) that --strict turns into an error.
. "$(dirname "${BASH_SOURCE[0]}")/lib/checks.sh"
bin="$1" src="$2"
cd "$tmp" || exit 1
runs=("turntable --size 64x36 --frames 8 --range 0-1 --spp 4"
      "render $src/scenes/zoo/metronome.json --frames 0-1 --look path --size 64x32 --spp 4"
      "render $src/scenes/zoo/metronome.json --frames 0-1 --look game --size 64x32")
k=0
for r in "${runs[@]}"; do
  k=$((k + 1))
  # shellcheck disable=SC2086
  "$bin" --quiet $r -o "native$k/f.####.png" >"native$k.log" 2>&1 && ok || bad "native run $k: $(head -c 400 "native$k.log")"
  for isa in avx2 sse4.2; do
    # shellcheck disable=SC2086
    MR_EMBREE_CONFIG="isa=$isa" "$bin" --quiet $r -o "$isa$k/f.####.png" >"$isa$k.log" 2>&1; rc=$?
    [ "$rc" -eq 0 ] && ok || bad "run $k with isa=$isa exited $rc: $(head -c 400 "$isa$k.log")"
    for f in native$k/*.png; do
      g="$isa$k/$(basename "$f")"
      [ -f "$g" ] || { bad "run $k with isa=$isa: no $(basename "$f")"; continue; }
      "$bin" diff "$g" "$f" --fail 0.004 --failpercent 1 >/dev/null 2>&1 && ok || bad "run $k: isa=$isa gives another image than the native kernels ($(basename "$f"))"
    done
  done
done
for k in 1 2; do
  # shellcheck disable=SC2086
  MR_RT_ISA=baseline "$bin" --quiet ${runs[$((k - 1))]} -o "base$k/f.####.png" >"base$k.log" 2>&1 && ok || bad "run $k with MR_RT_ISA=baseline: $(head -c 400 "base$k.log")"
  for f in native$k/*.png; do
    cmp -s "$f" "base$k/$(basename "$f")" && ok || bad "run $k: MR_RT_ISA=baseline gives other bytes than the CPU's kernels ($(basename "$f"))"
  done
done
MR_RT_ISA=avx9 "$bin" turntable --size 16x9 --frames 2 --range 0-0 --spp 1 -o w.png >w.log 2>&1 && ok || bad "MR_RT_ISA=avx9 failed: $(head -c 400 w.log)"
grep -q "warning: MR_RT_ISA=avx9: expected auto, baseline or x86-64-v3" w.log && ok || bad "no warning for MR_RT_ISA=avx9: $(head -c 400 w.log)"
MR_RT_ISA=avx9 "$bin" --strict turntable --size 16x9 --frames 2 --range 0-0 --spp 1 -o s.png >s.log 2>&1
[ $? -ne 0 ] && [ ! -e s.0000.png ] && ok || bad "--strict with MR_RT_ISA=avx9 did not fail"
checks_summary isa
