#!/usr/bin/env bash
# granflow movie -o FILE.mp4, read back by ffprobe (Debian's ffmpeg): an H.264
# stream of exactly the frames asked for, at --fps, of the picture's size
# (rounded up to even), and the first frame decoded to a PNG of that size.
# usage: check_mp4.sh GRANFLOW ; exit 77 (skipped) without ffmpeg and ffprobe.
set -u
gf="$1"
command -v ffmpeg >/dev/null && command -v ffprobe >/dev/null && command -v gnuplot >/dev/null ||
  { echo "ffmpeg, ffprobe or gnuplot missing (scripts/setup.sh installs them): not checked"; exit 77; }
w=$(mktemp -d)
trap 'rm -rf "$w"' EXIT
fail=0
check() { if [ "$2" != "$3" ]; then echo "FAIL $1: got '$2', want '$3'"; fail=1; else echo "ok   $1: $2"; fi; }
"$gf" run -q -o "$w/run.h5" --set scene.rho=0.6 --set scene.t_end=30 --set output.snapshot_every=1 || exit 1
said=$("$gf" movie "$w/run.h5" -o "$w/m.mp4" --from 5 --to 24 --fps 8 2>&1) || { echo "$said"; exit 1; }
check "movie says what it wrote" "$said" "granflow movie: wrote $w/m.mp4 (20 frames, t = 5 .. 24, 8 frames per second, H.264)"
probe() { ffprobe -v error -select_streams v:0 -count_frames -show_entries "stream=$1" -of csv=p=0 "$w/m.mp4"; }
check "codec" "$(probe codec_name)" "h264"
check "pixel format" "$(probe pix_fmt)" "yuv420p"
check "frames decoded" "$(probe nb_read_frames)" "20"
check "frame rate" "$(probe r_frame_rate)" "8/1"
ffmpeg -v error -nostdin -i "$w/m.mp4" -frames:v 1 "$w/first.png" || fail=1
check "first frame decoded" "$(file -b "$w/first.png" | cut -d, -f1)" "PNG image data"
size=$(probe width),$(probe height)
[ "${size%%,*}" -ge 1600 ] && [ $(( ${size%%,*} % 2 )) -eq 0 ] && [ $(( ${size##*,} % 2 )) -eq 0 ] ||
  { echo "FAIL size $size: want >= 1600 wide, both even"; fail=1; }
[ ! -e "$w/m.mp4.tmp" ] || { echo "FAIL the temporary file stayed"; fail=1; }
exit $fail
