"""stripes, triangulate, gapflush and surface on simulator frames against their truth."""
import json
import os
import subprocess

import numpy as np
import pytest

import monosl
from conftest import small_sensor


def test_version():
    assert monosl.__version__.count(".") == 2


def test_gapflush_against_the_truth(thesis_joint):
    sim = thesis_joint
    truth = sim.to_dict()
    r = monosl.gapflush.measure(sim.sensor, sim.images[0], sim.laser_off[0])
    assert r.status == "ok"
    assert abs(r.gap_mm - truth["gap_mm"]) < 0.02
    assert abs(r.flush_mm - truth["flush_mm"]) < 0.02
    # Tolerances give a verdict; several frames are combined.
    r = monosl.gapflush.measure(sim.sensor, [sim.images[0]] * 2, [sim.laser_off[0]] * 2, gap_tolerance=(4.2, 0.1))
    assert r.verdict == "pass" and r.images_used == 2
    r = monosl.gapflush.measure(sim.sensor, sim.images[0], gap_tolerance=(5.0, 0.1))
    assert r.verdict == "fail"


def test_stripes_and_triangulation_against_the_truth(thesis_joint):
    sim = thesis_joint
    r = monosl.stripes.extract(sim.images[0], sim.laser_off[0], sensor=sim.sensor)
    assert r.status == "ok"
    assert sorted({p["plane"] for p in r.pieces}) == [0, 1, 2, 3, 4]
    assert r.centres.dtype == np.float64 and r.centres.shape == (len(r.centre_planes), 2)
    assert r.centres.shape[0] == sum(p["point_count"] for p in r.pieces)
    # Each true stripe point: the nearest extracted centre on its plane lies within a fraction
    # of a pixel, and triangulating the true pixel gives the true point in the laser frame.
    stripes = sim.to_dict()["views"][0]["stripes"]
    errors = []
    for piece in stripes:
        plane = piece["plane"]
        on_plane = r.centres[r.centre_planes == plane]
        for point in piece["points"][5:-5:20]:
            pixel = np.array(point["pixel"])
            # Stripes run across the image: the centre of the same column, the nearest in the row.
            column = on_plane[np.abs(on_plane[:, 0] - pixel[0]) <= 0.5]
            if len(column):
                near = np.min(np.abs(column[:, 1] - pixel[1]))
                if near < 1.0:
                    errors.append(near)
            laser = monosl.triangulate(sim.sensor, pixel[None, :], plane)[0]
            assert np.linalg.norm(laser - np.array(point["laser_mm"])) < 1e-3
    assert len(errors) > 50
    assert np.sqrt(np.mean(np.square(errors))) < 0.1 and max(errors) < 0.3


def test_surface_plane_grid_and_landing():
    sensor = small_sensor()
    sim = monosl.simulate.render("plane", sensor=sensor, parameters={"angle": 20}, render={"supersampling": 1})
    truth = sim.to_dict()
    r = monosl.surface.measure(sensor, sim.images[0], sim.laser_off[0], grid={"cell_mm": 2.0}, landing={"footprint_mm": 20})
    assert r.status == "ok"
    assert abs(r.angle_deg - truth["angle_deg"]) < 0.1
    assert r.cloud.shape[1] == 3 and r.cloud.dtype == np.float64 and len(r.cloud) == len(r.cloud_planes)
    assert r.grid_heights.shape == r.grid_support.shape and r.grid_support.dtype == bool
    assert r.grid_edges.shape == r.grid_support.shape and r.grid_edges.dtype == bool
    assert r.grid["smoothing"] == "robust" and r.grid["edge_nodes"] == r.grid_edges.sum()
    assert r.landing["verdict"] in ("safe", "unsafe", "unknown")
    # The cloud is flat: the RMS distance of its points from their best plane is the reported flatness.
    centred = r.cloud - r.cloud.mean(axis=0)
    rms = np.linalg.svd(centred, compute_uv=False)[2] / np.sqrt(len(r.cloud))
    assert rms < 0.1 and abs(rms - r.rms_mm) < 0.02


def test_surface_grid_smoothing_is_an_option():
    sensor = small_sensor()
    sim = monosl.simulate.render("plane", sensor=sensor, parameters={"angle": 10}, render={"supersampling": 1})
    quadratic = monosl.surface.measure(sensor, sim.images[0], sim.laser_off[0], grid={"cell_mm": 2.0, "smoothing": "quadratic"})
    assert quadratic.grid["smoothing"] == "quadratic" and quadratic.grid["solves"] == 1
    with pytest.raises(Exception, match="grid smoothing must be quadratic or robust, got 'tv'"):
        monosl.surface.measure(sensor, sim.images[0], sim.laser_off[0], grid={"smoothing": "tv"})


def _without_times(value):
    """A result dict without its timings, which differ from run to run."""
    if isinstance(value, dict):
        return {k: _without_times(v) for k, v in value.items() if "milliseconds" not in k}
    if isinstance(value, list):
        return [_without_times(v) for v in value]
    return value


def test_cli_json_is_to_dict(thesis_joint, tmp_path):
    sim = thesis_joint
    cli = os.environ.get("MONOSL_CLI", "monosl")
    image, off = tmp_path / "image.png", tmp_path / "image_off.png"
    monosl.write_image(str(image), sim.images[0])
    monosl.write_image(str(off), sim.laser_off[0])
    assert np.array_equal(monosl.read_image(str(image)), sim.images[0])
    run = lambda *args: json.loads(subprocess.run([cli, *args, "--json"], check=True, capture_output=True, text=True).stdout)
    from_cli = run("gapflush", "--sensor", "thesis", "--background", str(off), str(image))
    from_python = monosl.gapflush.measure(sim.sensor, sim.images[0], sim.laser_off[0]).to_dict()
    assert _without_times(from_cli) == _without_times(from_python)
    from_cli = run("stripes", "--sensor", "thesis", "--background", str(off), str(image))
    from_python = monosl.stripes.extract(sim.images[0], sim.laser_off[0], sensor=sim.sensor).to_dict()
    assert _without_times(from_cli) == _without_times(from_python)
