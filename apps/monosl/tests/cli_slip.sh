#!/bin/sh
# monosl slip end to end: a simulated sequence with one slip event at frame 2.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
"$simulator" simulate slip_sequence --sensor slip -o "$dir" --frames 4 --event-frames 2 --slips 0.8 --rotations 0 \
  --supersampling 2 --speckle 0.2 >/dev/null
"$monosl" slip --sensor "$dir/sensor.yaml" --json --truth "$dir/truth.json" "$dir"/frame_*.png >"$dir/out.jsonl" 2>"$dir/err.txt"
cat "$dir/out.jsonl" "$dir/err.txt"
test "$(wc -l <"$dir/out.jsonl")" -eq 4
grep -q '"event":true.*"frame":2,.*"slip_mm":0\.[78]' "$dir/out.jsonl"
test "$(grep -c '"event":true' "$dir/out.jsonl")" -eq 1
grep -q 'events 1 of 1 found, 0 missed, 0 false' "$dir/err.txt"
# A frame without the object: a status and no numbers.
"$simulator" simulate plane --sensor slip -o "$dir/plane" >/dev/null
"$monosl" slip --sensor "$dir/sensor.yaml" --json "$dir/plane"/*.png | grep -q '"status":"no_rectangle"'
! "$monosl" slip --sensor "$dir/sensor.yaml" --json "$dir/plane"/*.png | grep -q slip_mm
