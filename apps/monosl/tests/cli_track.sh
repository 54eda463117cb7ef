#!/bin/sh
# monosl track end to end: a simulated ball sequence with a full occlusion.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
"$simulator" simulate ball_sequence -o "$dir" --frames 60 --occlusions 20:10 --illumination "" --viewpoint "" --radius 14 \
  --width 320 --height 240 >/dev/null
"$monosl" track --json --truth "$dir/truth.json" --overlay-video "$dir/track.avi" "$dir"/frame_*.png >"$dir/out.jsonl" 2>"$dir/err.txt"
cat "$dir/err.txt"
test "$(wc -l <"$dir/out.jsonl")" -eq 60
test -s "$dir/track.avi"
head -1 "$dir/out.jsonl" | grep -q '"found":true,"frame":0,.*"mode":"detect"'
sed -n 2p "$dir/out.jsonl" | grep -q '"mode":"track".*"x":'
grep -q '"lost":true' "$dir/out.jsonl"
# On target in at least 95 % of the frames where it is half in view.
percent=$(sed -n 's/.*(\([0-9]*\)\.[0-9] %).*/\1/p' "$dir/err.txt")
test "$percent" -ge 95
# The video written reads back as input, with the start given.
"$monosl" track --init "$(sed -n 1p "$dir/out.jsonl" | sed 's/.*"r":\([0-9.]*\).*"x":\([0-9.]*\),"y":\([0-9.]*\).*/\2,\3,\1/')" "$dir/track.avi" | tail -1 | grep -q track
# Bad input: a clear error, exit code 2.
fails '--init' "$monosl" track --init 1,2 "$dir/frame_0000.png"
