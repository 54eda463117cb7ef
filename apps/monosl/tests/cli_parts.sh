#!/bin/sh
# `monosl --version` names the version, the git commit and the optional parts
# built in; a command whose part this build lacks says so in one line on
# stderr with exit code 2, whatever options it is given.
set -eu
monosl="$1"
. "$(dirname "$0")/lib.sh"
cd "$dir"

"$monosl" --version >version.txt
contains "^monosl [0-9][0-9]*\.[0-9][0-9]*\.[0-9][0-9]* (commit [0-9a-f]\{12\}" version.txt
contains "^built with: " version.txt
contains "^built without: " version.txt
[ "$(wc -l <version.txt)" -eq 3 ]

if built "the station"; then
  "$monosl" serve --help >serve_help.txt
  contains "--config" serve_help.txt
else
  fails "^monosl: error: monosl was built without the station (MONOSL_WITH_STATION" "$monosl" serve --demo
  fails "monosl was built without the station (" "$monosl" serve --config station.yaml --port 0
  contains "built without: .*the station (" version.txt
fi

if ! built "Aravis cameras"; then
  fails "^monosl: error: monosl was built without Aravis cameras (MONOSL_WITH_ARAVIS" "$monosl" camera list
  fails "monosl was built without Aravis cameras (" "$monosl" gapflush --sensor thesis --source aravis:Fake_1 --max-frames 1
  contains "built without: .*Aravis cameras (" version.txt
fi

if built "the station" && ! built "PostgreSQL"; then
  fails "^monosl: error: monosl was built without PostgreSQL (" \
    "$monosl" serve --demo --port 0 --data data --db postgresql://gauge@127.0.0.1:1/results
fi
if built "the station" && ! built "MQTT"; then
  fails "^monosl: error: monosl was built without MQTT (" "$monosl" serve --demo --port 0 --data data --mqtt 127.0.0.1:1883
fi
