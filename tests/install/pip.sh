#!/bin/sh
# pip.sh SOURCE WORK PYTHON: `pip install --no-build-isolation SOURCE` into a
# virtual environment made by PYTHON (Debian's python3) with
# --system-site-packages (numpy from Debian), then monosl used from there:
# imported from the environment, its stubs beside it, a joint measured.
set -eu
source=$1 work=$2 python=$3
venv=$work/venv
rm -rf "$venv"
mkdir -p "$work"
"$python" -m venv --system-site-packages "$venv"
# Where the extension is built: beside build/, so that ccache's objects of build/ are used.
MONOSL_PIP_BUILD_DIR=${MONOSL_PIP_BUILD_DIR:-$source/build-pip} \
  "$venv/bin/python" -m pip install --no-build-isolation --no-input --quiet "$source" >"$work/pip.log" 2>&1 ||
  { tail -50 "$work/pip.log"; exit 1; }
cd "$work"
PYTHONPATH="" "$venv/bin/python" - "$venv" <<'PY'
import os, sys
import monosl

venv = sys.argv[1]
folder = os.path.dirname(monosl.__file__)
assert folder.startswith(venv + "/"), f"monosl imported from {folder}, not from the environment {venv}"
for stub in ("__init__.pyi", "gapflush.pyi", "py.typed"):
    assert os.path.exists(os.path.join(folder, stub)), f"no {stub} in {folder}"
sim = monosl.simulate.render("gapflush", parameters={"gap": 4.2, "flush": 0.7}, render={"supersampling": 1})
result = monosl.gapflush.measure(sim.sensor, sim.images[0], sim.laser_off[0])
assert result.status == "ok", result.status
assert abs(result.gap_mm - 4.2) < 0.05 and abs(result.flush_mm - 0.7) < 0.05, (result.gap_mm, result.flush_mm)
print(f"pip: monosl {monosl.__version__} from {folder}: gap {result.gap_mm:.4f} mm, flush {result.flush_mm:.4f} mm")
PY
"$venv/bin/python" -m pip show monosl | grep -q "^Version: " || { echo "pip does not know monosl"; exit 1; }
"$venv/bin/python" -m pip uninstall --yes --quiet monosl
if PYTHONPATH="" "$venv/bin/python" -c "import monosl, sys; sys.exit(not monosl.__file__.startswith('$venv/'))" 2>/dev/null; then
  echo "monosl is still in the environment after pip uninstall"
  exit 1
fi
