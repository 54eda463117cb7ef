"""Shared frames for the monosl Python tests: simulator renders with their truth."""
import functools

import pytest

import monosl


def small_sensor(**design):
    """A five-line sensor with the thesis module's field of view at a quarter of its resolution."""
    base = dict(image_width=648, image_height=486, pixel_pitch_um=2.2 * 2590 / 648)
    base.update(design)
    return monosl.Sensor.design(**base)


@functools.lru_cache(maxsize=None)
def joint(gap=4.2, flush=0.7, seed=1):
    """A gap & flush frame of the thesis sensor (5 megapixels) with its laser-off frame."""
    return monosl.simulate.render("gapflush", seed=seed, parameters={"gap": gap, "flush": flush}, render={"supersampling": 1})


@pytest.fixture(scope="session")
def thesis_joint():
    return joint()
