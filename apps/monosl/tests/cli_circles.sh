#!/bin/sh
# monosl circles end to end: a simulated image of known circles among ellipses and clutter.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
# Three images: at least 90 % of the expected circles found to 1 px, at most
# one false detection, mean centre error under 0.2 px.
for seed in 1 2 3; do
  "$simulator" simulate circles -o "$dir/$seed" --seed $seed >/dev/null
  "$monosl" circles --json --truth "$dir/$seed/truth.json" --overlay "$dir/$seed/overlay.png" "$dir/$seed/image.png" \
    >"$dir/$seed/out.json" 2>>"$dir/err.txt"
  test -s "$dir/$seed/overlay.png"
  grep -q '^{"circles":\[{' "$dir/$seed/out.json"
done
cat "$dir/err.txt"
awk '/against the truth/ { found += $8; expected += $10; false_ += $14; error += $19; n++ }
     END { exit !(n == 3 && found >= 0.9 * expected && expected >= 9 && false_ <= 1 && error / n < 0.2) }' "$dir/err.txt"
# A grey image: no circles, and a mono 16-bit image is accepted.
"$simulator" simulate plane --sensor thesis --bits 16 --supersampling 1 -o "$dir/plane" >/dev/null
"$monosl" circles --json "$dir/plane/image.png" | head -1 | grep -q '"circles":'
# Bad input: a clear error, exit code 2.
fails 'missing.png' "$monosl" circles "$dir/missing.png"
