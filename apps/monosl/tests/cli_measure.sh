#!/bin/sh
# The measuring commands end to end on simulated frames of the thesis sensor:
# gap & flush (one and two frames, each with its laser-off image), a plane's
# angle and distance, the stripes; and bad input.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"

"$simulator" simulate sample_pattern --position S1 --seed 1 -o "$dir/s1a" >/dev/null
"$simulator" simulate sample_pattern --position S1 --seed 2 -o "$dir/s1b" >/dev/null
# A laser-off image given before the image it belongs to.
"$monosl" gapflush --sensor "$dir/s1a/sensor.yaml" --json --background "$dir/s1a/image_off.png" "$dir/s1a/image.png" \
  --nominal-gap 10.2 --tol-gap 0.1 >"$dir/one.json"
cat "$dir/one.json"
grep -q '"status":"ok"' "$dir/one.json"
grep -q '"verdict":"pass"' "$dir/one.json"
near "$(number gap_mm "$dir/one.json")" 10.164 0.02
near "$(number flush_mm "$dir/one.json")" 0.94 0.03
# Two frames, two laser-off images, repeated options.
"$monosl" gapflush --sensor "$dir/s1a/sensor.yaml" --json --background "$dir/s1a/image_off.png" --background "$dir/s1b/image_off.png" \
  "$dir/s1a/image.png" "$dir/s1b/image.png" >"$dir/two.json"
grep -q '"images_used":2' "$dir/two.json"
# One background for two images: a clear error, exit code 2.
fails 'one --background per image' "$monosl" gapflush --sensor "$dir/s1a/sensor.yaml" --background "$dir/s1a/image_off.png" \
  "$dir/s1a/image.png" "$dir/s1b/image.png"

"$simulator" simulate plane --angle 30.55 --seed 3 -o "$dir/plane" >/dev/null
"$monosl" surface --sensor "$dir/plane/sensor.yaml" --json --background "$dir/plane/image_off.png" "$dir/plane/image.png" >"$dir/plane.json"
grep -q '"status":"ok"' "$dir/plane.json"
near "$(number angle_deg "$dir/plane.json")" 30.55 0.05
near "$(number range_mm "$dir/plane.json")" 220 0.05
# The height grid of a flat frame with its edge mask: nothing straddles a step; a smoothing by a wrong name is refused.
"$monosl" surface --sensor "$dir/plane/sensor.yaml" --json --background "$dir/plane/image_off.png" "$dir/plane/image.png" \
  --cell 2 --smoothing quadratic --grid-edges "$dir/edges.png" >"$dir/grid.json"
grep -q '"smoothing":"quadratic"' "$dir/grid.json"
grep -q '"edge_nodes":0' "$dir/grid.json"
test -s "$dir/edges.png"
fails "grid smoothing must be quadratic or robust, got 'tv'" "$monosl" surface --sensor "$dir/plane/sensor.yaml" --smoothing tv --grid "$dir/h.tiff" "$dir/plane/image.png"

"$monosl" stripes --sensor "$dir/plane/sensor.yaml" --json --background "$dir/plane/image_off.png" "$dir/plane/image.png" >"$dir/stripes.json"
test "$(grep -o '"plane":[0-4]' "$dir/stripes.json" | sort -u | wc -l)" -eq 5
# A frame of the wrong size for the sensor: exit code 2 and the sizes named.
"$simulator" simulate plane --sensor slip -o "$dir/small" >/dev/null
fails '1280' "$monosl" gapflush --sensor "$dir/s1a/sensor.yaml" "$dir/small/image.png"
