"""slip, circles, track, calibrate and simulate on simulator frames against their truth."""
import numpy as np
import pytest

import monosl
from conftest import small_sensor


def test_slip_tracker_follows_the_true_slip():
    sensor = monosl.Sensor.builtin("slip")
    sim = monosl.simulate.render("slip_sequence", sensor=sensor, render={"supersampling": 1})
    views = sim.to_dict()["views"]
    tracker = monosl.slip.SlipTracker(sensor)
    errors = []
    for image, view in list(zip(sim.images, views))[:30]:
        reading = tracker.update(image)
        if reading.status == "ok":
            errors.append(abs(reading.slip_mm - view["slip_mm"]))
    assert len(errors) >= 27
    assert max(errors) < 0.1


def test_circles_found_where_they_are():
    sim = monosl.simulate.render("circles", seed=3)
    found = monosl.circles.detect(sim.images[0])
    assert found.circles_xyr.shape == (len(found.circles), 3)
    expected = [c for c in sim.to_dict()["circles"] if c["expected"]]
    hits = 0
    for c in expected:
        d = np.hypot(found.circles_xyr[:, 0] - c["x"], found.circles_xyr[:, 1] - c["y"])
        k = int(np.argmin(d)) if len(d) else -1
        hits += k >= 0 and d[k] < 1.0 and abs(found.circles_xyr[k, 2] - c["r"]) < max(1.5, 0.05 * c["r"])
    assert hits >= 0.9 * len(expected)
    # An option with the C++ name and default changes what is found; an unknown one is refused.
    assert len(monosl.circles.detect(sim.images[0], min_radius_px=40).circles) < len(found.circles)
    with pytest.raises(monosl.Error, match="min_radius"):
        monosl.circles.detect(sim.images[0], min_radius=40)


def test_tracker_stays_on_the_target():
    sim = monosl.simulate.render("ball_sequence", parameters={"frames": 40, "occlusions": "", "illumination": "", "viewpoint": ""})
    frames = sim.to_dict()["frames"]
    tracker = monosl.track.Tracker()
    near = 0
    for image, truth in zip(sim.images, frames):
        state = tracker.update(image)
        if state.found and np.hypot(state.x - truth["x"], state.y - truth["y"]) < 5:
            near += 1
    assert near >= 36


def test_intrinsics_recovered():
    # A wide lens with distortion, boards tilted up to 50°: every parameter is well determined.
    sensor = monosl.Sensor.design(image_width=648, image_height=486, pixel_pitch_um=8.8, focal_length_mm=6.0,
                                  working_distance_mm=150, working_half_range_mm=50, distortion=[-0.15, 0.08, 0, 0, 0])
    boards = monosl.simulate.render("calib_chessboard", sensor=sensor, render={"supersampling": 2},
                                    parameters={"poses": 16, "square": 6, "board": "7x5", "tilt": 50, "distance": 150})
    camera = monosl.calibrate.intrinsics(boards.images, chessboard=(7, 5), square_mm=6)
    k_true, k = sensor.camera_matrix, np.array(camera.camera_matrix)
    assert abs(k[0, 0] / k_true[0, 0] - 1) < 0.005 and abs(k[1, 1] / k_true[1, 1] - 1) < 0.005
    assert abs(k[0, 2] - k_true[0, 2]) < 2 and abs(k[1, 2] - k_true[1, 2]) < 2
    assert abs(camera.distortion[0] + 0.15) < 0.02
    assert camera.rms_px < 0.5


def test_laser_planes_recovered():
    sensor = small_sensor(line_count=3)

    views = monosl.simulate.render("calib_rectangle", sensor=sensor, render={"supersampling": 1})
    result = monosl.calibrate.laser(sensor, views.images, views.laser_off, rectangle=tuple(views.to_dict()["rectangle_mm"]))
    assert isinstance(result.sensor, monosl.Sensor) and result.sensor.plane_count == 3
    for found, true in zip(result.sensor.laser_planes, sensor.laser_planes):
        found = found if found[:3] @ true[:3] > 0 else -found  # (n, d) and (−n, −d) are one plane
        assert np.degrees(np.arccos(min(1.0, found[:3] @ true[:3]))) < 0.1
        assert abs(found[3] - true[3]) < 0.2


def test_simulate_a_scene_dict_and_a_sensor_file(tmp_path):
    sensor = small_sensor()
    path = str(tmp_path / "sensor.yaml")
    sensor.save(path)
    loaded = monosl.Sensor.load(path)
    assert loaded.plane_count == 5 and np.allclose(loaded.laser_planes, sensor.laser_planes, atol=1e-9)
    assert loaded.show()["laser_planes"] == 5
    scene = {"primitives": [{"type": "rectangle", "size": [200, 200], "pose": {"translation": [0, 0, 220], "rotation_deg": [180, 0, 0]}}]}
    sim = monosl.simulate.render(scene, sensor=sensor, render={"supersampling": 1, "bits": 16})
    assert sim.images[0].dtype == np.uint16 and sim.images[0].shape == (486, 648)
    r = monosl.surface.measure(sensor, sim.images[0], sim.laser_off[0])
    assert r.status == "ok" and abs(r.range_mm - 220) < 0.1
    with pytest.raises(monosl.Error, match="no option"):
        monosl.simulate.render("plane", sensor=sensor, render={"supersampling": 1, "colr": True})
