#!/bin/sh
# monosl calibrate and triangulate end to end on simulated views with known
# answers: the camera's intrinsics from chessboards, the laser planes from
# laser-on/laser-off pairs of a dark rectangle (checked by triangulating with
# the true and the calibrated sensor), the ray–plane geometry of triangulate;
# and bad input.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
cd "$dir"

# Intrinsics: the slip sensor's camera (fx = fy = 2133.33 px, principal point 639.5, 479.5).
"$simulator" simulate calib_chessboard --sensor slip --board 7x5 --square 6 --poses 10 --tilt 50 --distance 150 -o boards >/dev/null
"$monosl" calibrate intrinsics --board 7x5 --square 6 -o camera.yaml boards/board_*.png >intrinsics.txt 2>/dev/null
cat intrinsics.txt
read_fx() { sed -n 's/^camera: fx \([0-9.]*\) fy \([0-9.]*\) cx \([0-9.]*\) cy \([0-9.]*\).*/\1 \2 \3 \4/p' intrinsics.txt; }
set -- $(read_fx)
near "$1" 2133.33 10
near "$2" 2133.33 10
near "$3" 639.5 12
near "$4" 479.5 12
grep -q '^camera_matrix' camera.yaml

# Laser planes: five planes of the thesis sensor from five poses of a 30×20 mm rectangle.
"$simulator" simulate calib_rectangle --sensor thesis --poses 5 --supersampling 1 -o rectangle >/dev/null
set --
for k in 0 1 2 3 4; do set -- "$@" --pair "rectangle/pose_0$k.png" "rectangle/pose_0${k}_off.png"; done
"$monosl" calibrate laser --camera rectangle/sensor.yaml --rectangle 30x20 "$@" -o laser.yaml >laser.txt
cat laser.txt
grep -q '^laser: 5 plane(s)' laser.txt
# The calibrated sensor puts stripe pixels where the true one does: within
# 0.05 mm of depth wherever the true point is inside the working range.
compared=0
for pixel in 400,300 1294,500 1294,970 1294,1400 2200,1700; do
  for plane in 0 1 2 3 4; do
    "$monosl" triangulate --sensor rectangle/sensor.yaml --plane "$plane" --json "$pixel" >true.json
    "$monosl" triangulate --sensor laser.yaml --plane "$plane" --json "$pixel" >calibrated.json
    true_z=$(sed 's/.*"camera_mm":\[[^,]*,[^,]*,\([-0-9.e]*\)\].*/\1/' true.json)
    calibrated_z=$(sed 's/.*"camera_mm":\[[^,]*,[^,]*,\([-0-9.e]*\)\].*/\1/' calibrated.json)
    if awk -v z="$true_z" 'BEGIN { exit !(z > 160 && z < 280) }'; then
      near "$calibrated_z" "$true_z" 0.05
      compared=$((compared + 1))
    fi
  done
done
test "$compared" -ge 5

# Triangulate: the point lies on the pixel's ray, x/z = (u − cx)/fx, and on the
# thesis sensor's middle plane, which holds the laser's Z axis (laser y = 0).
"$monosl" triangulate --sensor thesis --plane 2 --json 2000,970 >middle.json
cat middle.json
awk -F'[][,]' '{ x = $2; z = $4; ly = $8; exit !((x / z - 705.5 / 7272.7273) ^ 2 < 1e-14 && ly ^ 2 < 1e-12) }' middle.json
test "$("$monosl" triangulate --sensor thesis --json 1294,970 | grep -c '"status":"ok"')" -eq 5

# Bad input: exit code 2 and the problem named.
fails "the file does not exist" "$monosl" sensor show /nonexistent/sensor.yaml
fails "not expected: --bogus" "$monosl" sensor show thesis --bogus
fails "expected 2 comma-separated numbers" "$monosl" triangulate 1,2,3
fails "outside the 2590×1942 image" "$monosl" triangulate 99999,5
fails "'abc' is not a number" "$monosl" triangulate abc
fails "at least 3 needed" "$monosl" calibrate laser --camera rectangle/sensor.yaml --rectangle 30x20 \
  --pair rectangle/pose_00.png rectangle/pose_00_off.png -o one.yaml
fails "give the camera calibration with --camera" "$monosl" calibrate laser --rectangle 30x20 \
  --pair rectangle/pose_00.png rectangle/pose_00_off.png
fails "no 7×5 chessboard found" "$monosl" calibrate intrinsics --board 7x5 --square 6 -o none.yaml \
  rectangle/pose_00.png rectangle/pose_01.png
# Views that cannot support a calibration: refused with the reason, no file written.
set -- boards/board_00.png
fails "boards/board_00.png: the same view as boards/board_00.png: a repeated view adds no information" \
  "$monosl" calibrate intrinsics --board 7x5 --square 6 -o repeated.yaml "$1" "$1" "$1" "$1" "$1" "$1"
# A board size that is not the board's: named at once, smaller or larger.
fails "a 7×5 chessboard is in view, not 9×6" "$monosl" calibrate intrinsics --board 9x6 --square 6 -o wrong.yaml \
  boards/board_00.png boards/board_01.png boards/board_02.png
"$simulator" simulate calib_chessboard --sensor slip --board 9x6 --square 6 --poses 2 --distance 180 -o boards96 >/dev/null
fails "a 9×6 chessboard is in view, not 8×6 (give its size with --board)" \
  "$monosl" calibrate intrinsics --board 8x6 --square 6 -o smaller.yaml boards96/board_*.png
fails "rectangle/pose_00.png: 2590×1942 pixels, where boards/board_00.png has 1280×960: give views of one camera at one resolution" \
  "$monosl" calibrate intrinsics --board 7x5 --square 6 -o sizes.yaml boards/board_*.png rectangle/pose_00.png
fails "pitch_mm (the square size) must be 0.01…10000 mm, got -5" "$monosl" calibrate intrinsics --board 7x5 --square -5 \
  -o negative.yaml boards/board_00.png
set --
for k in 0 1 2 3; do set -- "$@" --pair "rectangle/pose_0$k.png" "rectangle/pose_0${k}_off.png"; done
fails "4 of 4 poses show 5 laser lines, but 3 were asked for" "$monosl" calibrate laser --camera rectangle/sensor.yaml \
  --rectangle 30x20 --lines 3 "$@" -o three.yaml
set --
for k in 0 1 2; do set -- "$@" --pair "rectangle/pose_0${k}_off.png" "rectangle/pose_0${k}_off.png"; done
fails "0 usable poses, at least 3 needed: rectangle/pose_00_off.png: no laser line found on the target; rectangle/pose_01_off.png" \
  "$monosl" calibrate laser --camera rectangle/sensor.yaml --rectangle 30x20 "$@" -o dark.yaml
test ! -e one.yaml && test ! -e none.yaml && test ! -e repeated.yaml && test ! -e wrong.yaml && test ! -e three.yaml && test ! -e dark.yaml
echo "cli calibrate: ok"
