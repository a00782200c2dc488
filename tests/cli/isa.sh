#!/usr/bin/env bash
# cli.isa — the code paths of CPUs without AVX-512. Embree picks its kernels by the CPU; on AVX2
# and SSE4.2 it splits mobrender's 16-wide camera packets, and its check of the inactive lanes'
# garbage aborted every path render there ("Assertion `all(valid, ray.valid())' failed") while this
# AVX-512 machine never showed it. MR_EMBREE_CONFIG=isa=… forces those kernels here: the default
# scene, a zoo scene with the path and the game look must render (exit 0) under each, and give the
# image of the machine's own kernels: at most 1 % of the pixels more than 1/255 apart (the kernels
# round differently where a ray grazes an edge: 3 of 2048 pixels of the metronome differ).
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
checks_summary isa
