#!/bin/sh
# monosl stripes with two exposures of one view: the long one clips the
# stripes, the short one does not; fused, no stripe pixel is clipped.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
"$simulator" simulate gapflush -o "$dir/long" --exposure 4 --seed 3 >/dev/null
"$simulator" simulate gapflush -o "$dir/short" --exposure 1 --seed 3 >/dev/null
sensor="$dir/long/sensor.yaml"
share() { sed -n 's/.*"saturated_fraction":\([-0-9.e]*\),"status".*/\1/p' "$1"; }  # the result's, not a piece's

"$monosl" stripes --sensor "$sensor" --json "$dir/long/image.png" >"$dir/long.json"
awk -v s="$(share "$dir/long.json")" 'BEGIN { exit !(s > 0.5) }'
"$monosl" gapflush --sensor "$sensor" "$dir/long/image.png" >"$dir/long.txt"
contains 'saturated — [0-9]* % of stripe pixels clipped: shorten the exposure or add a short one' "$dir/long.txt"

"$monosl" stripes --sensor "$sensor" --json "$dir/long/image.png" --short "$dir/short/image.png" --exposure-ratio 4 >"$dir/fused.json"
contains '"status":"ok"' "$dir/fused.json"
awk -v s="$(share "$dir/fused.json")" 'BEGIN { exit !(s == 0) }'
"$monosl" stripes --sensor "$sensor" --json "$dir/long/image.png" --background "$dir/long/image_off.png" \
  --short "$dir/short/image.png" --short-background "$dir/short/image_off.png" --exposure-ratio 4 >"$dir/fused_off.json"
contains '"status":"ok"' "$dir/fused_off.json"
awk -v s="$(share "$dir/fused_off.json")" 'BEGIN { exit !(s == 0) }'

# Bad input: one line on stderr, exit 2.
"$simulator" simulate plane --sensor slip -o "$dir/other" >/dev/null
fails 'does not match the long one' "$monosl" stripes "$dir/long/image.png" --short "$dir/other/image.png" --exposure-ratio 4
fails 'must be above 1, got 1' "$monosl" stripes "$dir/long/image.png" --short "$dir/short/image.png" --exposure-ratio 1
fails 'must be above 1, got 0.5' "$monosl" stripes "$dir/long/image.png" --short "$dir/short/image.png" --exposure-ratio 0.5
fails '--short needs --exposure-ratio' "$monosl" stripes "$dir/long/image.png" --short "$dir/short/image.png"
fails 'for both exposures' "$monosl" stripes "$dir/long/image.png" --background "$dir/long/image_off.png" \
  --short "$dir/short/image.png" --exposure-ratio 4
fails 'go with --short' "$monosl" stripes "$dir/long/image.png" --exposure-ratio 4
