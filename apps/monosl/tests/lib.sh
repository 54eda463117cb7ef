# Helpers shared by the command-line tests. Source it after setting $monosl:
#   . "$(dirname "$0")/lib.sh"
# It makes $dir, a temporary folder removed on exit, and traces each command
# (with the test's own stderr) into $dir/trace: a failing test prints the
# trace's end, so the log names the command that failed. A test that starts
# a server sets $also_on_exit to the command that stops it.
dir=$(mktemp -d)
exec 2>"$dir/trace"
set -x
also_on_exit=""
finish() {
  rc=$?
  set +x
  if [ "$rc" -ne 0 ]; then
    echo "$(basename "$0") failed (exit $rc); its last commands:"
    tail -n 30 "$dir/trace"
  fi
  eval "$also_on_exit"
  rm -rf "$dir"
}
trap finish EXIT
# The program that makes a test's simulated frames: $monosl, or MONOSL_TEST_SIMULATOR when set. The
# sanitized run sets the release build's program: the frames are the same, the simulator runs sanitized
# in its own unit tests and in the tests' bad-input checks, and the commands that measure the frames are
# what the command-line tests check.
simulator=${MONOSL_TEST_SIMULATOR:-$monosl}
# A sanitized build runs several times slower: CMake sets MONOSL_TEST_TIME_SCALE,
# and every time limit is that many times longer.
scale=${MONOSL_TEST_TIME_SCALE:-1}

# built PART: this monosl has the optional part PART, as `monosl --version` names it
# ("the station", "Aravis cameras", "PostgreSQL", "MQTT", "Python").
built() { "$monosl" --version | grep "^built with: " | grep -q -- "$1"; }

# number KEY FILE: the first number under "KEY" in a JSON file.
number() { sed -n "s/.*\"$1\":\([-0-9.e]*\).*/\1/p" "$2" | head -1; }

# near A B TOLERANCE: |A − B| ≤ TOLERANCE.
near() {
  if ! awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; then
    echo "$1 is not within $3 of $2"
    return 1
  fi
}

# contains PATTERN FILE: FILE holds PATTERN (grep -q); otherwise FILE is printed, so the log shows what it held.
contains() {
  if ! grep -q -- "$1" "$2"; then
    echo "$2 lacks '$1'; it holds:"
    cat "$2"
    return 1
  fi
}

# fails PATTERN COMMAND…: exit code exactly 2 and one line on stderr holding PATTERN.
fails() {
  pattern="$1"
  shift
  set +e
  timeout $((60 * scale)) "$@" >"$dir/fails.out" 2>"$dir/fails.err"
  rc=$?
  set -e
  if [ "$rc" -ne 2 ]; then echo "exit $rc, not 2: $*"; cat "$dir/fails.err"; exit 1; fi
  if [ "$(wc -l <"$dir/fails.err")" -ne 1 ]; then echo "stderr is not one line: $*"; cat "$dir/fails.err"; exit 1; fi
  if ! grep -q -- "$pattern" "$dir/fails.err"; then echo "stderr lacks '$pattern': $*"; cat "$dir/fails.err"; exit 1; fi
}
