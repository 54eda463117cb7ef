"""The scripts in examples/ run and measure what they say."""
import os
import subprocess
import sys

EXAMPLES = os.path.join(os.path.dirname(__file__), "..", "..", "examples")


def run(script, *args):
    return subprocess.run([sys.executable, os.path.join(EXAMPLES, script), *args], check=True, capture_output=True, text=True).stdout


def test_measure_joint():
    out = run("measure_joint.py", "3.5", "0.4")
    assert "status ok, verdict pass" in out
    gap_error = float(out.split("gap ")[1].split("error ")[1].split(" µm")[0])
    assert abs(gap_error) < 20


def test_plot_height_grid(tmp_path):
    path = str(tmp_path / "grid.png")
    assert "wrote" in run("plot_height_grid.py", path)
    assert open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
