#!/usr/bin/env bash
# cli.overlap — overlapped writing (src/job/job_writer.c): frame N is written while frame N+1
# renders. For PNG (with a background), EXR with AOV layers and an encoded GIF/APNG, the files of
# --write-queue 1 and the default (2) equal those of --write-queue 0 (each frame written before
# the next renders) byte for byte; progress lines stay in frame order; --skip-existing keeps the
# frames it should; a write that fails mid-run still ends the run with exit 4 and its message, and
# no later frame is written.
. "$(dirname "${BASH_SOURCE[0]}")/lib/checks.sh"
bin="$1" src="$2"
cd "$tmp" || exit 1
scene="$src/scenes/zoo/metronome.json"
common=(render "$scene" --frames 0-5 --look path --size 64x32 --spp 4 --seed 2)
for q in 0 1 2 default; do
  qa=(--write-queue "$q"); [ "$q" = default ] && qa=()
  "$bin" "${common[@]}" "${qa[@]}" --background white -o "q$q/png/f.####.png" >"q$q.log" 2>&1 || bad "q$q png: $(cat "q$q.log")"
  "$bin" --quiet "${common[@]}" "${qa[@]}" --aov depth,id -o "q$q/exr/f.####.exr" >log 2>&1 || bad "q$q exr: $(cat log)"
  "$bin" --quiet "${common[@]}" "${qa[@]}" -o "q$q/anim.gif" >log 2>&1 || bad "q$q gif: $(cat log)"
  "$bin" --quiet "${common[@]}" "${qa[@]}" --apng -o "q$q/anim.png" >log 2>&1 || bad "q$q apng: $(cat log)"
done
n=$(find q0 -type f | wc -l)
[ "$n" -eq 14 ] && ok || bad "--write-queue 0 wrote $n files, expected 14"
for q in 1 2 default; do
  for f in $(cd q0 && find . -type f | sort); do
    cmp -s "q0/$f" "q$q/$f" && ok || bad "$f differs between --write-queue 0 and $q"
  done
  # progress lines name frames 0..5 in order
  got="$(grep -o '^frame [0-9]*' "q$q.log" | tr '\n' ' ')"
  [ "$got" = "frame 0 frame 1 frame 2 frame 3 frame 4 frame 5 " ] && ok || bad "q$q progress order: '$got'"
done
# --skip-existing with the writer: the current frames are kept, the removed ones written again
cp -r q0/png skip
rm skip/f.0002.png skip/f.0004.png
"$bin" "${common[@]}" --background white --skip-existing -o "skip/f.####.png" >skip.log 2>&1 || bad "skip-existing: $(cat skip.log)"
[ "$(grep -c 'is current, skipped' skip.log)" -eq 4 ] && ok || bad "skip-existing did not skip 4 frames: $(cat skip.log)"
for f in q0/png/*; do cmp -s "$f" "skip/$(basename "$f")" && ok || bad "skip-existing: $(basename "$f") differs"; done
# a write failing mid-run (frame 2's folder is a file): exit 4 with the message, frames 0 and 1 written, none after
for q in 0 2; do
  mkdir "fail$q" && touch "fail$q/o02"
  (cd "fail$q" && "$bin" "${common[@]}" --write-queue "$q" -o 'o##/x.png' >log 2>&1); rc=$?
  [ "$rc" -eq 4 ] && ok || bad "q$q: a failed write exits $rc, expected 4"
  grep -q 'o02/x.png: error: the output folder cannot be created' "fail$q/log" && ok || bad "q$q: no message: $(cat "fail$q/log")"
  [ -f "fail$q/o00/x.png" ] && [ -f "fail$q/o01/x.png" ] && [ ! -e "fail$q/o03" ] && ok ||
    bad "q$q: after a failed frame 2: $(cd "fail$q" && find . | sort | tr '\n' ' ')"
done
"$bin" "${common[@]}" --write-queue 9 -o x.png >log 2>&1; rc=$?
[ "$rc" -eq 2 ] && grep -q -- '--write-queue expects 0..8' log && ok || bad "--write-queue 9: exit $rc $(cat log)"
checks_summary cli.overlap
