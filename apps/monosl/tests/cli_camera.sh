#!/bin/sh
# Live acquisition end to end: Aravis's in-process fake camera playing
# simulated joints of known gaps, measured frame by frame; a
# folder as a stream; a camera that delivers nothing; and Aravis's fake
# GigE Vision camera on the loopback interface, reached over the network.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
cd "$dir"

"$monosl" camera list --fake | grep -q '^aravis:Fake_1 '
"$monosl" camera list --fake --json | grep -q '"source":"aravis:Fake_1"'

mkdir fill
for gap in 3 4 5; do
  "$simulator" simulate gapflush --gap "$gap" --supersampling 1 --laser-off off -o "g$gap" >/dev/null
  cp "g$gap/image.png" "fill/joint_$gap.png"
done
# The fake camera plays the joints in name order, one per frame, in a loop.
# A live stream never waits: a frame that arrives while both workers are busy
# is dropped and counted, so on a loaded machine fewer than 9 may be measured
# (the first four always are: they find the queue empty). Each measured frame
# must be its joint's, known from its camera frame id, and every frame
# received must be measured or counted as dropped.
fps=$((4 / scale > 0 ? 4 / scale : 1))
"$monosl" gapflush --source "aravis:Fake_1?fill=$dir/fill&fps=$fps" --max-frames 9 --threads 2 --json \
  >camera.jsonl 2>camera.err
cat camera.err
measured=$(wc -l <camera.jsonl)
test "$measured" -ge 4
first_id=$(number frame_id camera.jsonl)
while read -r line; do
  echo "$line" >frame.json
  grep -q '"status":"ok"' frame.json
  near "$(number gap_mm frame.json)" $((3 + ($(number frame_id frame.json) - first_id) % 3)) 0.05
  grep -q '"source":"aravis:Fake_1#' frame.json
  grep -q '"latency_ms":' frame.json
done <camera.jsonl
contains "received 9, measured $measured, dropped by the camera 0, dropped by monosl $((9 - measured));" camera.err

# --trigger range: only the frames with the joint in range, three at a time
# combined into one result; the frames without a target are left out. The
# frames come from a folder, whose stream measures every frame (a camera's
# could drop one on a loaded machine and change the groups).
mkdir trigger
"$simulator" simulate gapflush --gap 4 --supersampling 1 -o empty >/dev/null
cp empty/image_off.png trigger/a_empty.png
cp empty/image_off.png trigger/c_empty.png
for seed in 1 2 3; do
  for gap in 4 5; do
    "$simulator" simulate gapflush --gap "$gap" --seed "$seed" --supersampling 1 --laser-off off -o "t$gap$seed" >/dev/null
  done
  cp "t4$seed/image.png" "trigger/b_gap4_$seed.png"
  cp "t5$seed/image.png" "trigger/d_gap5_$seed.png"
done
"$monosl" gapflush --source "dir:$dir/trigger" --trigger range --combine 3 --max-frames 8 --json \
  >trigger.jsonl 2>/dev/null
test "$(wc -l <trigger.jsonl)" -eq 2
sed -n 1p trigger.jsonl >first.json
sed -n 2p trigger.jsonl >second.json
near "$(number gap_mm first.json)" 4 0.02
near "$(number gap_mm second.json)" 5 0.02
grep -q '"images_used":3' first.json
grep -q '"images_used":3' second.json
fails "for a stream" "$monosl" gapflush --trigger range g3/image.png

# A folder as a stream.
"$monosl" gapflush --source "dir:$dir/fill" --json >folder.jsonl 2>/dev/null
test "$(grep -c '"status":"ok"' folder.jsonl)" -eq 3

# A watched folder: images measured as they appear.
mkdir watched
(sleep 0.5; cp fill/joint_3.png watched/a.png; sleep 0.3; cp fill/joint_5.png watched/b.png) &
timeout $((30 * scale)) "$monosl" gapflush --source "dir:$dir/watched?watch=1" --max-frames 2 --json >watched.jsonl 2>/dev/null
sed -n 1p watched.jsonl >w1.json
sed -n 2p watched.jsonl >w2.json
near "$(number gap_mm w1.json)" 3 0.05
near "$(number gap_mm w2.json)" 5 0.05

# Ctrl-C ends a camera stream cleanly: exit 0 and the summary says so.
"$monosl" gapflush --source "aravis:Fake_1?fill=$dir/fill&fps=$fps" --json >interrupted.jsonl 2>interrupted.err &
stream=$!
for attempt in $(seq 1 $((200 * scale))); do
  if [ -s interrupted.jsonl ] && [ "$(wc -l <interrupted.jsonl)" -ge 5 ]; then break; fi
  sleep 0.1
done
kill -INT "$stream"
rc=0
wait "$stream" || rc=$?
test "$rc" -eq 0
grep -q '; .*(interrupted)$' interrupted.err
test "$(wc -l <interrupted.jsonl)" -ge 5

# Bad sources and a camera that stops delivering: exit code 2 and the problem named.
fails "unknown frame source" "$monosl" gapflush --source ftp://camera
fails "not found; monosl camera list" "$monosl" gapflush --source aravis:NoSuchCamera_9
fails "unknown setting 'shutter'" "$monosl" gapflush --source "aravis:Fake_1?shutter=2"
fails "not both" "$monosl" gapflush --source "dir:$dir/fill" g3/image.png
fails "has no digital output line to switch the laser" "$monosl" gapflush --source aravis:Fake_1 --background-every 10
fails "is not a camera" "$monosl" gapflush --source "dir:$dir/fill" --background-every 10
fails "are for a stream" "$monosl" gapflush --max-frames 3 g3/image.png
set +e
"$monosl" gapflush --source "aravis:Fake_1?fps=0.1&timeout=0.3" --max-frames 3 >stalled.out 2>stalled.err
rc=$?
set -e
test "$rc" -eq 2
contains 'no frame within 0.30 s' stalled.err

# The fake GigE Vision camera on the loopback interface: found by discovery,
# its features set, and a stream that delivers nothing over loopback ends
# with a clear error rather than a hang.
arv-fake-gv-camera-0.8 -i 127.0.0.1 >gv.log 2>&1 &
gv=$!
also_on_exit="kill $gv 2>/dev/null"
found=no
for attempt in $(seq 1 $((10 * scale))); do
  if "$monosl" camera list | grep -q '^aravis:Aravis-Fake-GV01 .*GigEVision 127.0.0.1'; then found=yes; break; fi
  sleep 0.5
done
test "$found" = yes
set +e
timeout $((30 * scale)) "$monosl" gapflush --source "aravis:Aravis-Fake-GV01?exposure=2000&gain=2&timeout=1" --max-frames 2 --json >gv.jsonl 2>gv.err
rc=$?
set -e
cat gv.err
# Either the frames arrive (the fake pattern has no laser stripes) or the stream reports that none came.
if [ "$rc" -eq 0 ]; then
  test "$(grep -c '"status":"no_stripes"' gv.jsonl)" -eq 2
else
  test "$rc" -eq 2
  grep -q 'camera Aravis-Fake-GV01: no frame within 1.00 s' gv.err
fi
echo "cli camera: ok"
