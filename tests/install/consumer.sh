#!/bin/sh
# consumer.sh PREFIX SOURCE WORK: configures the project SOURCE
# (tests/consumer) against the monosl installed under PREFIX, builds it in
# WORK and runs its measurement on the installed libraries.
set -eu
prefix=$1 source=$2 work=$3
mkdir -p "$work"
launcher=""
if command -v ccache >/dev/null; then launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
cmake -S "$source" -B "$work" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release $launcher >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work" -j 2 >"$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
"$work/measure_joint"
if ldd "$work/measure_joint" | grep "libmonosl_" | grep -v "=> $prefix/"; then
  echo "measure_joint uses the libraries above, not the installed ones"
  exit 1
fi
