#!/bin/sh
# stage.sh BUILD STAGE PREFIX LIBDIR: installs BUILD into STAGE as DESTDIR, as
# `cmake --install` would into PREFIX, and checks what is there: the program
# runs from the stage on the staged libraries, the libraries carry their
# SONAME, the public headers are there and the internal ones are not, and no
# installed file points back into the build folder.
set -eu
build=$1 stage=$2 prefix=$3 libdir=$4
root=$stage$prefix
rm -rf "$stage"
DESTDIR="$stage" cmake --install "$build" >"$build/stage.log" 2>&1 || { cat "$build/stage.log"; exit 1; }

missing=""
for f in bin/monosl include/monosl/core/sensor.h include/monosl/core/version.h include/monosl/core/build_parts.h \
         include/monosl/gapflush/gauge.h include/monosl/surface/surface_measurement.h \
         $libdir/cmake/monosl/monoslConfig.cmake $libdir/cmake/monosl/monoslConfigVersion.cmake $libdir/cmake/monosl/monoslTargets.cmake \
         $libdir/pkgconfig/monosl.pc share/man/man1/monosl.1.gz share/man/man1/monosl-serve.1.gz share/doc/monosl/README.md \
         share/doc/monosl/CHANGELOG.md; do
  [ -e "$root/$f" ] || missing="$missing $f"
done
if [ -n "$missing" ]; then echo "not installed:$missing"; exit 1; fi
for f in include/monosl/stripe/centre.h include/monosl/testing include/monosl/station include/monosl/core/option_check.h; do
  if [ -e "$root/$f" ]; then echo "an internal header is installed: $f"; exit 1; fi
done

# Shared libraries: libmonosl_core.so → .so.MAJOR.MINOR (the SONAME) → .so.VERSION.
if [ -e "$root/$libdir/libmonosl_core.so" ]; then
  soname=$(readelf -d "$root/$libdir/libmonosl_core.so" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
  case "$soname" in libmonosl_core.so.[0-9]*) ;; *) echo "libmonosl_core.so has SONAME '$soname'"; exit 1 ;; esac
  [ -e "$root/$libdir/$soname" ] || { echo "no $soname beside libmonosl_core.so"; exit 1; }
fi

if grep -rl "$build" "$root/$libdir/cmake" "$root/$libdir/pkgconfig" "$root/include"; then
  echo "the files above name the build folder $build"
  exit 1
fi
if readelf -d "$root/bin/monosl" | grep -E "R(UN)?PATH" | grep -q "$build"; then
  echo "the installed program's RUNPATH names the build folder"
  exit 1
fi
"$root/bin/monosl" --version
if ldd "$root/bin/monosl" | grep "libmonosl_" | grep -v "=> $root/"; then
  echo "the installed program uses the libraries above, not the installed ones"
  exit 1
fi
