#!/usr/bin/env bash
# cli.render_encode — render/turntable straight into one encoded file (-o x.mp4 / .webm / .mov /
# .gif / .png --apng): frame count, size, frame rate and alpha read back with ffprobe; the APNG's
# frames equal the PNG sequence of the same render pixel for pixel; a killed render leaves no file
# under the final name; a frame field or --shard with an encoded output is refused (exit 3).
. "$(dirname "${BASH_SOURCE[0]}")/lib/checks.sh"
bin="$1" src="$2"
command -v ffprobe >/dev/null || { echo "SKIP cli.render_encode: ffprobe is not installed (package ffmpeg)"; exit 77; }
cd "$tmp" || exit 1
common=(--quiet turntable --frames 6 --size 64x48 --spp 2 --seed 3)
probe() { ffprobe -v error -count_frames -select_streams v:0 -show_entries "stream=$2" -of default=nw=1:nk=1 "$1" 2>/dev/null | tr '\n' ' '; }
fps=$(grep -o '"fps"[^,}]*' "$src/scenes/default.json" | grep -o '[0-9.]*' | head -1)
fps=${fps:-20}
for f in pup.mp4 pup.webm pup.mov pup.gif; do
  "$bin" "${common[@]}" -o "$f" >log 2>&1 || { bad "-o $f: $(cat log)"; continue; }
  [ -s "$f" ] && ok || bad "$f not written"
  got="$(probe "$f" width,height,nb_read_frames)"
  [ "$got" = "64 48 6 " ] && ok || bad "$f: width height frames = '$got'"
  rate="$(probe "$f" r_frame_rate)"
  tol=0.0001; [ "${f##*.}" = gif ] && tol=0.05 # GIF delays are whole centiseconds: 1/12 s is 8 cs
  awk -v r="${rate% }" -v f="$fps" -v t="$tol" 'BEGIN { split(r, a, "/"); d = a[1] / a[2] - f; exit !(a[2] > 0 && d * d <= (t * f) ^ 2) }' && ok ||
    bad "$f: frame rate $rate, expected $fps (the scene's)"
done
pf="$(probe pup.webm pix_fmt) $(ffprobe -v error -show_entries stream_tags=alpha_mode -of default=nw=1:nk=1 pup.webm)"
case "$pf" in *1*) ok ;; *) bad "webm has no alpha: $pf" ;; esac
case "$(probe pup.mov pix_fmt)" in *yuva444p*) ok ;; *) bad "mov has no alpha: $(probe pup.mov pix_fmt)" ;; esac
case "$(probe pup.mp4 pix_fmt)" in *yuv420p*) ok ;; *) bad "mp4 is not yuv420p" ;; esac
# APNG: the same frames as the PNG sequence of the same render
"$bin" "${common[@]}" --apng -o pup.png >log 2>&1 && [ -s pup.png ] && ok || bad "--apng -o pup.png: $(cat log)"
"$bin" "${common[@]}" -o 'seq/p.####.png' >log 2>&1 || bad "PNG sequence: $(cat log)"
ffmpeg -v error -i pup.png -vf "select=eq(n\,3)" -frames:v 1 -pix_fmt rgba -y apng3.png 2>/dev/null
"$bin" diff apng3.png seq/p.0003.png --fail 0 --failpercent 0 >log 2>&1 && ok || bad "APNG frame 3 differs from the PNG: $(tail -2 log)"
# a view transform reaches encoded files as it reaches PNGs: --view aces APNG frame 3 = the PNG's
"$bin" "${common[@]}" --exposure 2 --view aces --apng -o va.png >log 2>&1 || bad "--view aces --apng: $(cat log)"
"$bin" "${common[@]}" --exposure 2 --view aces -o 'vseq/p.####.png' >log 2>&1 || bad "--view aces PNGs: $(cat log)"
ffmpeg -v error -i va.png -vf "select=eq(n\,3)" -frames:v 1 -pix_fmt rgba -y va3.png 2>/dev/null
"$bin" diff va3.png vseq/p.0003.png --fail 0 --failpercent 0 >log 2>&1 && ok || bad "--view aces APNG frame 3 differs from the PNG: $(tail -2 log)"
"$bin" diff va3.png apng3.png --fail 0.02 >/dev/null 2>&1 && bad "--view aces changed nothing in the APNG" || ok
# refused: a frame field, --shard
"$bin" "${common[@]}" -o 'v.####.mp4' >log 2>&1
[ $? = 3 ] && grep -q "no frame field" log && ok || bad "a frame field in a video name: $(cat log)"
"$bin" "${common[@]}" --shard 0/2 -o v.webm >log 2>&1
[ $? = 3 ] && grep -q "mobrender encode" log && [ ! -e v.webm ] && ok || bad "--shard with a video: $(cat log)"
# killed mid-render: nothing under the final name (the hidden temporary file may stay)
"$bin" --quiet turntable --frames 200 --size 96x72 --spp 16 -o killed.webm >/dev/null 2>&1 &
pid=$!
sleep 2
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
[ ! -e killed.webm ] && ok || bad "a killed render left killed.webm"
checks_summary cli.render_encode
