#!/bin/sh
# Bad input of every class a user meets gets exit code 2 and one line on
# stderr naming the problem; measurements without a trustworthy answer get
# an honest status. Each check runs the exact command.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
cd "$dir"

"$simulator" simulate gapflush --gap 4 --supersampling 1 -o g1 >/dev/null
"$simulator" simulate gapflush --gap 4.5 --supersampling 1 -o g2 >/dev/null

# Two frames of one joint that disagree: an honest status, no number picked.
"$monosl" gapflush --json g1/image.png g2/image.png >two.json
grep -q '"status":"inconsistent"' two.json

# Files that are not what they should be.
python3 -c "print('a: ' + '[' * 40000 + ']' * 40000)" >deep.yaml
fails "nested more than 64" "$monosl" sensor show deep.yaml
fails "nested more than 64" "$monosl" gapflush --sensor deep.yaml g1/image.png
fails "nested more than 64" "$monosl" calibrate laser --camera deep.yaml --rectangle 30x20 --pair g1/image.png g1/image_off.png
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
mkfifo pipe.avi
fails "pipe.avi: is not a regular file" "$monosl" gapflush --source pipe.avi
fails "pipe is not a serial device" "$monosl" slip --sensor slip --serial pipe g1/image.png
fails "a_long_name.png: cannot read the image (File name too long)" "$monosl" stripes "$(printf 'a%.0s' $(seq 300))_a_long_name.png"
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
for name, values in [("huge_k1", "1e6, 0, 0, 0, 0"), ("folding_k1", "-50, 0, 0, 0, 0")]:
    distortion = "distortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ " + values + " ]\n"
    open(name + ".yaml", "w").write(text.replace("laser_planes:", distortion + "laser_planes:"))
PY
fails "principal point" "$monosl" sensor show far_centre.yaml
fails "focal lengths" "$monosl" sensor show tiny_focal.yaml
fails "image_width must be an integer 1…1000000" "$monosl" sensor show huge_width.yaml
fails "appears twice" "$monosl" sensor show twice_sensor.yaml
fails "distortion coefficients must be finite and within ±1000" "$monosl" sensor show huge_k1.yaml
fails "fold the image back on itself before pixel" "$monosl" sensor show folding_k1.yaml
python3 -c "print('laser_colour: \"' + 'x' * 5000000 + '\"')" >long_string.yaml
fails "long_string.yaml: missing key image_width" "$monosl" sensor show long_string.yaml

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
fails "2…200" "$monosl" calibrate intrinsics --board 2147483647x2147483647 --square 5 -o cam.yaml g1/image.png
fails "pitch_mm (the square size) must be 0.01…10000 mm, got inf" "$monosl" calibrate intrinsics --board 9x6 --square inf -o cam.yaml g1/image.png
fails "--square must be positive" "$monosl" simulate calib_chessboard --square -5 -o out
fails "--radius must be a number, got 'nan'" "$monosl" simulate gapflush --radius nan -o out
fails "--radius must be a number, got 'nan'" "$monosl" simulate ball_sequence --radius nan -o out
fails "--heights must be comma-separated numbers" "$monosl" simulate steps --heights 1,nan,2,3,4,5,6,7,8 -o out
fails "--event_frames must be comma-separated numbers" "$monosl" simulate slip_sequence --event-frames 10,nan -o out

# Hopeless images: an honest status or one line, within a bounded time
# (fails allows 60 s). 5-megapixel noise, black and white frames.
pixels=$((2590 * 1942))
{ printf 'P5\n2590 1942\n255\n'; head -c "$pixels" /dev/urandom; } >noise.pgm
{ printf 'P5\n2590 1942\n255\n'; head -c "$pixels" /dev/zero; } >black.pgm
{ printf 'P5\n2590 1942\n255\n'; head -c "$pixels" /dev/zero | tr '\0' '\377'; } >white.pgm
fails "only 0 of 1 views show the board" "$monosl" calibrate intrinsics --board 9x6 --square 25 -o cam.yaml noise.pgm
fails "only 0 of 3 views show the board" "$monosl" calibrate intrinsics --board 9x6 --square 25 -o cam.yaml noise.pgm black.pgm white.pgm
test ! -e cam.yaml
"$monosl" stripes --sensor thesis --json noise.pgm >noise.json
grep -q '"status":"no_stripes"' noise.json
if grep -q '"plane":[0-9]' noise.json; then echo "a laser line assigned on noise"; exit 1; fi
# A frame of another kind than the command needs: 16-bit colour for track.
python3 - <<'PY'
import struct, zlib
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
rows = b"".join(b"\0" + b"\x80\x00" * 3 * 8 for _ in range(8))
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 8, 8, 16, 2, 0, 0, 0))
open("colour16.png", "wb").write(png + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))
PY
fails "this one is 16-bit with 3 channel(s)" "$monosl" track --init 4,4,2 colour16.png

# Outputs: never over an input, never into a file posing as a folder.
cp g1/image.png in.png
fails "one of the inputs" "$monosl" gapflush --overlay in.png in.png
fails "one of the inputs" "$monosl" calibrate intrinsics --board 9x6 --square 5 -o in.png in.png
cmp in.png g1/image.png
touch a_file
fails "-o /dev/null/x: cannot make the folder (Not a directory)" "$monosl" simulate plane -o /dev/null/x
fails "--window: 1 required FLOAT missing" "$monosl" gapflush --window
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
# Other formats cut short: the format's own check, not the decoder's complaint.
head -c 3000000 noise.pgm >cut.pgm
fails "cut.pgm: the P5 image is incomplete (2999983 of 5029780 bytes)" "$monosl" stripes cut.pgm
printf '#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n' >frame.hdr
fails "frame.hdr: not an image monosl reads" "$monosl" stripes frame.hdr

# Truth files and JSON scenes: the file, the key and the problem named.
printf '{"gap_mm": "four", "flush_mm": 0}' >string_truth.json
fails "string_truth.json: gap_mm must be a number, got \"four\"" "$monosl" gapflush --truth string_truth.json g1/image.png
printf '{"gap_mm": null, "flush_mm": 0}' >null_truth.json
fails "null_truth.json: gap_mm must be a number, got null" "$monosl" gapflush --truth null_truth.json g1/image.png
printf 'ambient: 0.1\nprimitives:\n  - 5\n' >number_primitive.yaml
fails "number_primitive.yaml: primitives\[0\] must be a map of keys (material, name, pose, type), got number" "$monosl" simulate number_primitive.yaml -o out
printf 'primitives:\n  - {type: box, size: [1, 1, 1], material: 0.5}\n' >number_material.yaml
fails "primitives\[0\].material must be a map of keys" "$monosl" simulate number_material.yaml -o out
printf '{"frame": "laser", "frame": "camera", "primitives": []}' >twice.json
fails "twice.json: the key frame appears twice" "$monosl" simulate twice.json -o out
echo "cli reliability: ok"
