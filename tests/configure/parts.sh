#!/bin/sh
# parts.sh SOURCE WORK: the optional parts configured on a machine that lacks
# their dependencies (here pkg-config finds nothing): by default (AUTO) each is
# left out and the summary says why; an explicit ON stops the configuration
# with one message that names what to install.
set -eu
source=$1 work=$2
rm -rf "$work"
mkdir -p "$work"
# Only the configuration, without the parts' packages, the tests and Python.
configure() {
  name=$1
  shift
  cmake -S "$source" -B "$work/$name" -DMONOSL_TESTS=OFF -DMONOSL_BENCH=OFF -DMONOSL_WITH_PYTHON=OFF \
    -DPKG_CONFIG_EXECUTABLE=/bin/false "$@" >"$work/$name.log" 2>&1
}
# expect NAME TEXT: the configuration NAME said TEXT (CMake wraps its error messages: spaces and line ends are one).
expect() {
  text=$(printf '%s' "$2" | tr -s '[:space:]' ' ')
  tr -s '[:space:]' ' ' <"$work/$1.log" | grep -qF -- "$text" ||
    { cat "$work/$1.log"; echo "the configuration '$1' does not say: $2"; exit 1; }
}

configure auto || { cat "$work/auto.log"; echo "the configuration without the parts' packages failed"; exit 1; }
expect auto "  - the station: not built (MONOSL_WITH_STATION=AUTO, and libcpp-httplib-dev, libsqlite3-dev, libssl-dev was not found)"
expect auto "  - Aravis cameras: not built (MONOSL_WITH_ARAVIS=AUTO, and libaravis-dev was not found)"
expect auto "  - PostgreSQL: not built (the station is not built)"
expect auto "  - MQTT: not built (MONOSL_WITH_MQTT=AUTO, and libmosquitto-dev was not found)"
expect auto "  - Python: not built (MONOSL_WITH_PYTHON=OFF)"
grep -q "#define MONOSL_WITH_MQTT 0" "$work/auto/generated/monosl/core/build_parts.h" ||
  { echo "build_parts.h says MQTT is built"; exit 1; }

if configure mqtt_on -DMONOSL_WITH_MQTT=ON; then
  echo "MONOSL_WITH_MQTT=ON configured without libmosquitto"
  exit 1
fi
expect mqtt_on "MONOSL_WITH_MQTT=ON, but MQTT needs libmosquitto-dev, which was not found: install it (scripts/install-deps does), or configure with -DMONOSL_WITH_MQTT=OFF"
if configure postgres_on -DMONOSL_WITH_POSTGRES=ON; then
  echo "MONOSL_WITH_POSTGRES=ON configured without the station"
  exit 1
fi
expect postgres_on "MONOSL_WITH_POSTGRES=ON needs the station, which is not built"
rm -rf "$work"
