#!/bin/sh
# debian_packages.sh BUILD VERSION STATION PYTHON CONSUMER: makes the Debian
# packages of BUILD (what `make package` makes), checks their Depends: and
# conffiles, installs them into a scratch root with dpkg, checks the files,
# the station user, the systemd unit (systemd-analyze verify), the program
# and the Python package there, starts the station on the shipped
# configuration and with --demo, builds the project CONSUMER
# (tests/consumer) on the installed headers with find_package and measures a
# joint with it, and removes and purges the packages again. STATION and
# PYTHON: TRUE when built.
set -eu
build=$1 version=$2 station=$3 python=$4 consumer=$5
launcher=""
if command -v ccache >/dev/null; then launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
scale=${MONOSL_TEST_TIME_SCALE:-1}
export PATH="/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin:$PATH"
out=$build/package-test
# A fixed folder (not mktemp's), so that the compiler cache knows the consumer's objects from the last run.
work=$out/work
server=""
cleanup() {
  if [ -n "$server" ]; then kill "$server" 2>/dev/null || true; fi
}
trap cleanup EXIT
fail() {
  echo "$*"
  exit 1
}
# serve NAME OPTIONS…: the installed monosl serve starts a station (data in
# the work folder, any free port) and stops cleanly on SIGTERM.
serve() {
  name=$1
  shift
  "$root/usr/bin/monosl" serve "$@" --data "$work/data-$name" --port 0 >"$work/serve.out" 2>"$work/serve.err" &
  server=$!
  waited=0
  until grep -q "open http://" "$work/serve.out"; do
    kill -0 "$server" 2>/dev/null || { cat "$work/serve.err"; fail "monosl serve $* stopped before it served"; }
    [ "$waited" -lt $((600 * scale)) ] || fail "monosl serve $* did not start within $((60 * scale)) s"
    sleep 0.1
    waited=$((waited + 1))
  done
  kill -TERM "$server"
  wait "$server" || fail "monosl serve $* did not stop cleanly on SIGTERM"
  server=""
}

rm -rf "$out"
mkdir -p "$out" "$work"
cpack --config "$build/CPackConfig.cmake" -B "$out" >"$out/cpack.log" 2>&1 || { cat "$out/cpack.log"; fail "cpack failed"; }
deb=$out/monosl_${version}_amd64.deb
dev=$out/monosl-dev_${version}_amd64.deb
py=$out/python3-monosl_${version}_amd64.deb
packages="$deb $dev"
[ "$python" = TRUE ] && packages="$packages $py"
for p in $packages; do [ -f "$p" ] || fail "cpack made no $p; it made: $(ls "$out")"; done

# Depends: every library the program and monosl's libraries link, by the
# package that holds it; the -dev and Python packages on this very monosl.
depends=$(dpkg-deb -f "$deb" Depends)
dpkg-deb -x "$deb" "$work/unpacked"
# Each library once (dpkg -S takes a while).
needed_libraries=$(for binary in "$work/unpacked/usr/bin/monosl" "$work/unpacked"/usr/lib/libmonosl_*.so.*.*.*; do
  readelf -d "$binary" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'
done | grep -v '^libmonosl_' | sort -u)
for needed in $needed_libraries; do
  path=$(ldconfig -p | sed -n "s|^[[:space:]]*$needed (libc6,x86-64) => ||p" | head -1)
  [ -n "$path" ] || fail "$needed (needed by the program or its libraries) is not on this system"
  package=$(dpkg -S "$path" 2>/dev/null | head -1 | cut -d: -f1) || true
  [ -n "$package" ] || package=$(dpkg -S "$(readlink -f "$path")" | head -1 | cut -d: -f1)
  echo "$depends" | grep -q "\b$package\b" || fail "Depends: lacks $package (for $needed): $depends"
done
echo "$depends" | grep -q "systemd-sysusers | adduser" || fail "Depends: lacks the station user's maker: $depends"
dpkg-deb -f "$dev" Depends | grep -q "monosl (= $version)" || fail "monosl-dev does not depend on monosl $version"
if [ "$python" = TRUE ]; then
  dpkg-deb -f "$py" Depends | grep -q "python3-numpy" || fail "python3-monosl does not depend on python3-numpy"
fi
if [ "$station" = TRUE ]; then
  [ "$(dpkg-deb -I "$deb" conffiles)" = /etc/monosl/station.yaml ] || fail "the conffiles are not /etc/monosl/station.yaml"
fi

# Installed into a scratch root; the maintainer scripts run outside it with DPKG_ROOT set.
root=$work/root
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/etc"
touch "$root/var/lib/dpkg/status"
dpkg_root() {
  dpkg --root="$root" --log=/dev/null --force-depends --force-script-chrootless "$@" >"$work/dpkg.log" 2>&1 ||
    { cat "$work/dpkg.log"; fail "dpkg $* failed"; }
}
# shellcheck disable=SC2086
dpkg_root -i $packages
for f in usr/bin/monosl usr/lib/libmonosl_core.so.$(echo "$version" | cut -d. -f1-2) usr/share/man/man1/monosl.1.gz \
         usr/share/doc/monosl/README.md usr/include/monosl/gapflush/gauge.h usr/lib/cmake/monosl/monoslConfig.cmake \
         usr/lib/pkgconfig/monosl.pc; do
  [ -e "$root/$f" ] || fail "the packages did not install /$f"
done
[ "$(dpkg-query --admindir="$root/var/lib/dpkg" -W -f='${Status}' monosl)" = "install ok installed" ] || fail "monosl is not installed"

LD_LIBRARY_PATH="" "$root/usr/bin/monosl" --version >"$work/version"
cat "$work/version"
grep -q "^monosl $version (commit " "$work/version" || fail "monosl --version does not start with 'monosl $version (commit'"
if ldd "$root/usr/bin/monosl" | grep "libmonosl_" | grep -v "=> $root/usr/"; then
  fail "the installed program uses the libraries above, not the installed ones"
fi

if [ "$python" = TRUE ]; then
  [ -e "$root/usr/lib/python3/dist-packages/monosl/__init__.pyi" ] || fail "no stubs in the Python package"
  PYTHONDONTWRITEBYTECODE=1 PYTHONPATH="$root/usr/lib/python3/dist-packages" /usr/bin/python3 -c "
import monosl, sys
assert monosl.__file__.startswith('$root/'), monosl.__file__
assert monosl.__version__ == '$version', monosl.__version__
print('python3: import monosl', monosl.__version__, 'from', monosl.__file__)"
fi

if [ "$station" = TRUE ]; then
  unit=$root/usr/lib/systemd/system/monosl-serve.service
  [ -f "$unit" ] || fail "no monosl-serve.service"
  grep -qx "ExecStart=/usr/bin/monosl serve --config /etc/monosl/station.yaml" "$unit" || fail "the unit does not run /usr/bin/monosl serve --config /etc/monosl/station.yaml"
  grep -qx "User=monosl" "$unit" || fail "the unit does not run as monosl"
  grep -qx "StateDirectory=monosl" "$unit" || fail "the unit keeps no /var/lib/monosl"
  grep -q "^monosl:" "$root/etc/passwd" || fail "the package made no monosl user"
  [ -f "$root/etc/monosl/station.yaml" ] || fail "no /etc/monosl/station.yaml"
  # The unit as it is, its program looked for in the scratch root.
  sed "s|=/usr/bin/monosl |=$root/usr/bin/monosl |" "$unit" >"$work/monosl-serve.service"
  # (Its Documentation=man:monosl-serve(1) is looked up by man, in the scratch root.)
  MANPATH="$root/usr/share/man" systemd-analyze verify "$work/monosl-serve.service" || fail "systemd-analyze verify refuses monosl-serve.service"

  # The shipped configuration runs a station (its data here, on any free port), and so does --demo.
  serve "shipped" --config "$root/etc/monosl/station.yaml"
  serve "demo" --demo
fi

# The README's C++ program, built with find_package on the installed -dev package, measures a joint.
cmake -S "$consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$root/usr" -DCMAKE_BUILD_TYPE=Release $launcher \
  >"$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "tests/consumer does not configure on the packages"; }
cmake --build "$work/consumer" --target gauge >>"$work/consumer.log" 2>&1 || { cat "$work/consumer.log"; fail "gauge does not build on the packages"; }
"$root/usr/bin/monosl" simulate gapflush --gap 4.2 --flush 0.7 --supersampling 1 --seed 3 -o "$work/joint" >/dev/null
"$work/consumer/gauge" "$work/joint/image.png" | tee "$work/gauge.out"
awk '{ g = $2 + 0; f = $5 + 0; exit !(g > 4.15 && g < 4.25 && f > 0.65 && f < 0.75) }' "$work/gauge.out" ||
  fail "gauge did not measure gap 4.2 mm and flush 0.7 mm"

# Removed: the files go, the configuration stays; purged: it goes too.
dpkg_root -r monosl-dev monosl $( [ "$python" = TRUE ] && echo python3-monosl )
[ ! -e "$root/usr/bin/monosl" ] || fail "monosl is still there after dpkg -r"
[ ! -e "$root/usr/include/monosl" ] || fail "the headers are still there after dpkg -r"
if [ "$station" = TRUE ]; then
  [ -f "$root/etc/monosl/station.yaml" ] || fail "dpkg -r removed the configuration (a conffile stays until purged)"
fi
dpkg_root -P monosl monosl-dev $( [ "$python" = TRUE ] && echo python3-monosl )
[ ! -e "$root/etc/monosl/station.yaml" ] || fail "the configuration is still there after dpkg -P"
left=$(find "$root" -type f -not -path "$root/var/lib/dpkg/*" -not -path "$root/etc/*" | head -5)
[ -z "$left" ] || fail "files left after purging: $left"
rm -rf "$work"
echo "debian packages: ok ($(ls "$out"/*.deb | xargs -n1 basename | tr '\n' ' '))"
