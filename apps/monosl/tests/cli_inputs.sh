#!/bin/sh
# Inputs that look almost right: values out of any sensible range, options
# that do not go together, files that are damaged or far too large, outputs
# that cannot be written. Each gets exit code 2 and one line on stderr that
# names the problem (no library's own complaint before it), or a correct result.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
cd "$dir"

"$simulator" simulate gapflush --gap 4 --supersampling 1 -o g1 >/dev/null
"$simulator" simulate plane --supersampling 1 -o plane >/dev/null

# Poses no scan has: a turn of 1e308° would drop points without a word.
printf 'image,tx,ty,tz,rx,ry,rz\nimage.png,0,0,0,1e308,0,0\n' >turn.csv
fails "line 2: the rotation vector (rx, ry, rz) is a turn of more than 360°" "$monosl" surface --sensor plane/sensor.yaml --poses turn.csv plane/image.png
printf 'image,tx,ty,tz,rx,ry,rz\nimage.png,1e300,0,0,0,0,0\n' >far.csv
fails "line 2: tx must be within ±1000000 mm, got 1e300" "$monosl" surface --sensor plane/sensor.yaml --poses far.csv plane/image.png

# Options that do not go together.
fails "line_power gives 2 factor(s) for a sensor with 5 laser line(s)" "$monosl" simulate gapflush --line-power 1,1 -o lp
# An option's names are read by the library's one reader of them, with one message for a wrong one.
fails "stripe direction must be across or down, got 'sideways'" "$monosl" stripes --direction sideways g1/image.png
fails "reference side must be left or right, got 'top'" "$monosl" gapflush --sensor g1/sensor.yaml --reference top g1/image.png
fails "fix k3 must be auto, yes or no, got 'maybe'" "$monosl" calibrate intrinsics --board 9x6 --square 10 --fix-k3 maybe g1/image.png
fails "--combine goes with --trigger range" "$monosl" gapflush --sensor g1/sensor.yaml --combine 3 --each g1/image.png g1/image.png
fails "--combine is for a stream with --trigger range" "$monosl" gapflush --sensor g1/sensor.yaml --combine 3 g1/image.png
fails "--pair takes two images, the laser-on and the laser-off view of one pose: g1/image.png has no laser-off image" \
  "$monosl" calibrate laser --camera g1/sensor.yaml --rectangle 30x20 --pair g1/image.png -o laser.yaml

# A station refuses a source it can never open when it starts, not at its first measurement.
cat >station.yaml <<'YAML'
modules:
  - name: door
    measure: gapflush
    source: ftp://example.com/frames
YAML
if built "the station"; then
  fails "module door: unknown frame source 'ftp://example.com/frames'" "$monosl" serve --config station.yaml --port 0
fi

# A truth file with text where a number belongs names the file and the entry.
"$simulator" simulate circles -o circles >/dev/null
python3 -c "
import json
t = json.load(open('circles/truth.json'))
t['circles'][1]['r'] = 'ten'
json.dump(t, open('text_radius.json', 'w'))"
fails "text_radius.json circles\[1\]: r must be a number, got \"ten\"" "$monosl" circles --truth text_radius.json circles/image.png

# A sensor no buffer can hold.
sed 's/^image_width: .*/image_width: 200000/; s/^image_height: .*/image_height: 200000/' g1/sensor.yaml >huge.yaml
fails "huge.yaml: camera: the image is 200000 × 200000 = 40000000000 pixels; at most 268435456" "$monosl" sensor show huge.yaml

# A camera region beyond the sensor, or not in whole pixels.
if built "Aravis cameras"; then
  fails "roi: 0,0,5000,5000 does not lie inside the 2048×2048 sensor" \
    "$monosl" gapflush --source "aravis:Fake_1?roi=0,0,5000,5000" --max-frames 1
  fails "roi: x,y,width,height must be whole pixels" "$monosl" gapflush --source "aravis:Fake_1?roi=0,0,100.5,100" --max-frames 1
fi

# A start circle that no frame can hold is named as such, not taken for a colourless target.
fails "the initial circle's radius 5000 px does not fit the" "$monosl" track --init 100,100,5000 circles/image.png
fails "the initial circle's radius 1e+308 px does not fit the" "$monosl" track --init 100,100,1e308 circles/image.png

# A height grid's cell beyond any scan is refused as such, not left to the solver.
fails "height grid options: cell_mm must be 0.001…1000 mm, got 1e+308" "$monosl" surface --sensor plane/sensor.yaml --cell 1e308 --grid cell.tiff plane/image.png

# Damaged files: monosl's line alone, not libpng's or FFmpeg's before it.
python3 - <<'PY'
import struct, zlib
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)
def png(width, height, data, colour_type=0):
    header = struct.pack(">IIBBBBB", width, height, 8, colour_type, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(data)) + chunk(b"IEND", b"")
open("zero_width.png", "wb").write(png(0, 10, b"\0" * 10))
open("huge_header.png", "wb").write(png(60000, 60000, b"\0" * 100))
open("bomb.png", "wb").write(png(16000, 16000, b"\0" * 1000))
open("one_pixel.png", "wb").write(png(1, 1, b"\0\x20\x40\x80", colour_type=2))
open("cut.mp4", "wb").write(b"\0\0\0\x18ftypisom" + bytes(range(256)) * 4)
open("cut.mkv", "wb").write(b"\x1a\x45\xdf\xa3" + bytes(range(256)) * 4)
PY
fails "zero_width.png: the PNG header states an image of 0 × 10 pixels" "$monosl" stripes zero_width.png
fails "huge_header.png: the PNG header states 60000 × 60000 pixels" "$monosl" stripes huge_header.png
fails "bomb.png: the PNG file holds .* bytes of image data, too few" "$monosl" stripes bomb.png
fails "a 1×1 frame cannot show a circle of the smallest radius looked for (5 px): frames must be at least 11×11 px" \
  "$monosl" track one_pixel.png one_pixel.png
# OpenCV's video backends leave allocations of their own plugins (libusb, unloaded modules) that
# LeakSanitizer would report in a sanitized build: leak checking is off for these two commands only.
fails "cut.mp4: cannot open the video: it is damaged, cut short" env ASAN_OPTIONS=detect_leaks=0 "$monosl" gapflush --sensor g1/sensor.yaml cut.mp4
fails "cut.mkv: cannot open the video: it is damaged, cut short" env ASAN_OPTIONS=detect_leaks=0 "$monosl" gapflush --sensor g1/sensor.yaml cut.mkv

# An output that cannot be made: the system's reason in monosl's words, not the codec's.
fails "/proc/grid.tiff: cannot write the image (No such file or directory)" \
  "$monosl" surface --sensor plane/sensor.yaml --grid /proc/grid.tiff plane/image.png
fails "grid.jpeg2: cannot write the image" "$monosl" surface --sensor plane/sensor.yaml --grid grid.jpeg2 plane/image.png
"$monosl" surface --sensor plane/sensor.yaml --grid grid.tiff plane/image.png >/dev/null
/usr/bin/python3 -c "
import cv2
grid = cv2.imread('grid.tiff', cv2.IMREAD_UNCHANGED)
assert grid is not None and grid.dtype.name == 'float32' and grid.size > 100, grid"

# A stream that meets a bad frame: the results before it, then one line naming the frame and where the stream stopped.
cp zero_width.png frame_2.png
set +e
"$monosl" gapflush --sensor g1/sensor.yaml --each --json g1/image.png frame_2.png >stream.json 2>stream.err
rc=$?
set -e
test "$rc" -eq 2
test "$(wc -l <stream.json)" -eq 1
grep -q '"status":"ok"' stream.json
test "$(wc -l <stream.err)" -eq 1
grep -q "frame_2.png: the PNG header states an image of 0 × 10 pixels; the stream stopped there, after 1 frame(s) measured" stream.err
