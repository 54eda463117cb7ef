#!/bin/sh
# Streams of frames, each measured on its own on several threads: results in
# input order and against each frame's truth; a bad frame in the stream.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"

for gap in 2.5 3.5 4.5 5.5; do
  "$simulator" simulate gapflush --gap "$gap" --flush 0.4 --supersampling 1 --seed 3 -o "$dir/g$gap" >/dev/null
done
# Given out of order: the results come in the order given.
"$monosl" gapflush --each --json --threads 2 "$dir/g4.5/image.png" "$dir/g2.5/image.png" "$dir/g5.5/image.png" "$dir/g3.5/image.png" \
  >"$dir/stream.jsonl" 2>"$dir/stream.err"
cat "$dir/stream.jsonl" | cut -c1-160
test "$(wc -l <"$dir/stream.jsonl")" -eq 4
line=0
for gap in 4.5 2.5 5.5 3.5; do
  line=$((line + 1))
  row=$(sed -n "${line}p" "$dir/stream.jsonl")
  echo "$row" | grep -q "\"frame\":$((line - 1))"
  echo "$row" | grep -q "\"source\":\"$dir/g$gap/image.png\""
  echo "$row" | grep -q '"status":"ok"'
  near "$(echo "$row" | sed -n 's/.*"gap_mm":\([-0-9.e]*\).*/\1/p')" "$gap" 0.02
done
grep -q 'frames/s on 2 thread' "$dir/stream.err"

# The stripes of several images, one line each.
"$monosl" stripes --sensor thesis --threads 2 "$dir/g2.5/image.png" "$dir/g3.5/image.png" >"$dir/stripes.txt" 2>/dev/null
grep -c 'status ok' "$dir/stripes.txt" | grep -qx 2

# A missing frame in the middle: the frames before it are measured, then exit 2 naming it.
rc=0
"$monosl" gapflush --each --threads 2 "$dir/g2.5/image.png" "$dir/missing.png" "$dir/g3.5/image.png" >"$dir/bad.txt" 2>"$dir/bad.err" || rc=$?
test "$rc" -eq 2
grep -q 'missing.png' "$dir/bad.err"
grep -q 'g2.5/image.png: gap 2.5' "$dir/bad.txt"
# Options that belong to one measurement are refused in a stream.
fails 'leave them out' "$monosl" gapflush --each --overlay "$dir/o.png" "$dir/g2.5/image.png"
echo "cli stream: ok"
