#!/bin/sh
# Bad input of every class a user meets gets exit code 2 and one line on
# stderr naming the problem; measurements without a trustworthy answer get
# an honest status. Each check runs the exact command.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
cd "$dir"

"$monosl" simulate gapflush --gap 4 --supersampling 1 -o g1 >/dev/null
"$monosl" simulate gapflush --gap 4.5 --supersampling 1 -o g2 >/dev/null

# Two frames of one joint that disagree: an honest status, no number picked.
"$monosl" gapflush --json g1/image.png g2/image.png >two.json
grep -q '"status":"inconsistent"' two.json

# Files that are not what they should be.
python3 -c "print('a: ' + '[' * 40000 + ']' * 40000)" >deep.yaml
fails "nested more than 64" "$monosl" sensor show deep.yaml
fails "nested more than 64" "$monosl" gapflush --sensor deep.yaml g1/image.png
printf 'a: &a ["x","x","x","x","x","x","x","x","x"]\n' >laughs.yaml
for level in b c d e f g h i; do
  prev=$(tail -n 1 laughs.yaml | cut -c1)
  printf '%s: &%s [*%s,*%s,*%s,*%s,*%s,*%s,*%s,*%s,*%s]\n' "$level" "$level" "$prev" "$prev" "$prev" "$prev" "$prev" "$prev" "$prev" "$prev" "$prev" >>laughs.yaml
done
fails "expands to more than a million values" "$monosl" simulate laughs.yaml -o out
printf 'ambient: 0.1\nambient: 0.2\nprimitives: []\n' >twice.yaml
fails "appears twice" "$monosl" simulate twice.yaml -o out
"$monosl" sensor show thesis >/dev/null
mkfifo pipe
fails "not a regular file" "$monosl" stripes pipe
fails "not a regular file" "$monosl" sensor show pipe
fails "not a regular file" "$monosl" gapflush --sensor thesis --truth pipe g1/image.png
ln -s loop_a loop_b
ln -s loop_b loop_a
fails "symbolic links" "$monosl" stripes loop_a
fails "is a folder" "$monosl" stripes g1

# A sensor file with values no camera has.
sed 's/^\(camera_matrix:.*\)$/\1/' g1/sensor.yaml >/dev/null
python3 - <<'PY'
import re
text = open("g1/sensor.yaml").read()
data = re.search(r"camera_matrix: !!opencv-matrix\s+rows: 3\s+cols: 3\s+dt: d\s+data: \[([^\]]*)\]", text)
values = [v.strip() for v in data.group(1).split(",")]
for name, index, value in [("far_centre", 2, "1e300"), ("tiny_focal", 0, "1e-300")]:
    changed = list(values)
    changed[index] = value
    open(name + ".yaml", "w").write(text.replace(data.group(1), ", ".join(changed)))
open("huge_width.yaml", "w").write(re.sub(r"image_width: \d+", "image_width: 1e20", text))
open("twice_sensor.yaml", "w").write(text + "image_width: 2590\n")
PY
fails "principal point" "$monosl" sensor show far_centre.yaml
fails "focal lengths" "$monosl" sensor show tiny_focal.yaml
fails "image_width must be an integer 1…1000000" "$monosl" sensor show huge_width.yaml
fails "appears twice" "$monosl" sensor show twice_sensor.yaml

# Numbers out of range, where they are parsed.
for window in nan -5 0; do fails "surface_window_mm" "$monosl" gapflush --window "$window" g1/image.png; done
fails "tolerance" "$monosl" gapflush --nominal-gap 4 --tol-gap inf g1/image.png
fails "reference_axis must be a finite vector" "$monosl" surface --reference-axis 1e200,1e200,1e200 g1/image.png
fails "image is mono" "$monosl" stripes --channel red g1/image.png
fails "does not exist; the sensor's planes are 0…4" "$monosl" triangulate --sensor thesis 1294,970 --plane -7
fails "1…65535" "$monosl" slip --sensor slip --udp 127.0.0.1:99999 g1/image.png
fails "1…65535" "$monosl" slip --sensor slip --udp 127.0.0.1:0 g1/image.png
fails "whole number" "$monosl" simulate gapflush --seed -1 -o out
fails "within ±1000000" "$monosl" simulate gapflush --gap 1e308 -o out
fails "2…200" "$monosl" calibrate intrinsics --board 100000x100000 --square 5 -o cam.yaml g1/image.png

# Outputs: never over an input, never into a file posing as a folder.
cp g1/image.png in.png
fails "one of the inputs" "$monosl" gapflush --overlay in.png in.png
fails "one of the inputs" "$monosl" calibrate intrinsics --board 9x6 --square 5 -o in.png in.png
cmp in.png g1/image.png
touch a_file
fails "is a file, not a folder" "$monosl" simulate plane -o a_file
fails "is a file, not a folder" "$monosl" slip --sensor slip --overlay-dir a_file g1/image.png

# A folder named like a built-in scene does not hide the scene.
mkdir plane
"$monosl" simulate plane --supersampling 1 -o plane_out >/dev/null

# Commands and options that do not exist, or do not apply.
fails "unknown command 'frobnicate'; the commands are sensor" "$monosl" frobnicate
fails "unknown command 'extrinsics'; the commands are intrinsics, laser" "$monosl" calibrate extrinsics
fails "one-line sensor" "$monosl" slip --sensor thesis g1/image.png
fails "camera or laser option" "$monosl" simulate ball_sequence --colour=0.9,0.1,0.1 --frames 2 -o balls
"$monosl" simulate ball_sequence --target-colour 0.1,0.8,0.95 --frames 2 -o balls >/dev/null
# An image file cut short: one line, before the decoder complains on its own.
head -c 3000 g1/image.png >cut.png
fails "the PNG file is incomplete" "$monosl" stripes cut.png
# One byte changed inside the pixel data: the chunk's checksum, not libpng's message.
cp g1/image.png damaged.png
printf '\377' | dd of=damaged.png bs=1 seek=2000 conv=notrunc 2>/dev/null
fails "the PNG file is damaged (chunk" "$monosl" stripes damaged.png

# Truth files and JSON scenes: the file, the key and the problem named.
printf '{"gap_mm": "four", "flush_mm": 0}' >string_truth.json
fails "string_truth.json: gap_mm must be a number, got \"four\"" "$monosl" gapflush --truth string_truth.json g1/image.png
printf '{"frame": "laser", "frame": "camera", "primitives": []}' >twice.json
fails "twice.json: the key frame appears twice" "$monosl" simulate twice.json -o out
echo "cli reliability: ok"
