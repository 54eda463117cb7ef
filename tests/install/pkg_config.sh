#!/bin/sh
# pkg_config.sh PREFIX LIBDIR CXX: a program built with nothing but
# `pkg-config --cflags --libs monosl` from the monosl installed under PREFIX:
# the thesis sensor's stripe pixel at 220 mm, triangulated back to 220 mm.
set -eu
prefix=$1 libdir=$2 cxx=$3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export PKG_CONFIG_PATH="$prefix/$libdir/pkgconfig"
pkg-config --print-errors --exists monosl
cat >"$dir/round_trip.cc" <<'CC'
#include <cmath>
#include <cstdio>

#include "monosl/core/sensor_design.h"
#include "monosl/triangulate/triangulate.h"

int main() {
  const monosl::Sensor sensor = monosl::BuiltinSensor("thesis");
  const monosl::Triangulator triangulator(sensor);
  const Eigen::Vector2d pixel = sensor.StripePixelAt(2, 220.0);
  const monosl::TriangulatedPoint point = triangulator.Triangulate(pixel, 2);
  std::printf("plane 2 at 220 mm: pixel (%.2f, %.2f) → %.6f mm along laser Z\n", pixel.x(), pixel.y(), point.laser.z());
  return point.ok && std::abs(point.laser.z() - 220.0) < 1e-6 ? 0 : 1;
}
CC
# shellcheck disable=SC2046
"$cxx" $(pkg-config --cflags monosl) "$dir/round_trip.cc" -o "$dir/round_trip" $(pkg-config --libs monosl)
LD_LIBRARY_PATH="$prefix/$libdir" "$dir/round_trip"
