"""numpy in, numpy out: images read in place, and bad arrays refused with a clear monosl.Error."""
import numpy as np
import pytest

import monosl


def test_contiguous_images_are_read_in_place():
    for image in (np.zeros((48, 64), np.uint8), np.zeros((48, 64, 3), np.uint16), np.zeros((48, 64, 4), np.uint8)):
        assert monosl._monosl._image_view_address(image) == image.ctypes.data
    # A contiguous view into a larger array is read in place too.
    big = np.zeros((96, 64), np.uint8)
    assert monosl._monosl._image_view_address(big[48:]) == big[48:].ctypes.data


def test_the_caller_images_are_left_alone(thesis_joint):
    image = thesis_joint.images[0].copy()
    monosl.gapflush.measure(thesis_joint.sensor, image)
    assert np.array_equal(image, thesis_joint.images[0])


@pytest.mark.parametrize("array, message", [
    (np.zeros((48, 64), np.float32), "uint8 or uint16, got float32"),
    (np.zeros((48, 64), np.int16), "uint8 or uint16, got int16"),
    (np.zeros((48,), np.uint8), "H×W or H×W×C"),
    (np.zeros((2, 48, 64, 3), np.uint8), "H×W or H×W×C"),
    (np.zeros((48, 64, 2), np.uint8), "1, 3 or 4 channels"),
    (np.zeros((0, 64), np.uint8), "empty"),
    (np.zeros((48, 128), np.uint8)[:, ::2], "not C-contiguous"),
    (np.zeros((64, 48), np.uint8).T, "not C-contiguous"),
    ([[0, 1], [2, 3]], "expected a numpy array"),
])
def test_bad_arrays_raise_a_clear_error(array, message):
    with pytest.raises(monosl.Error, match=message):
        monosl.stripes.extract(array)
    assert issubclass(monosl.Error, ValueError)


def test_bad_arguments_name_the_problem(thesis_joint):
    sensor = thesis_joint.sensor
    small = np.zeros((100, 100), np.uint8)
    with pytest.raises(monosl.Error, match="2590×1942"):
        monosl.gapflush.measure(sensor, small)
    with pytest.raises(monosl.Error, match="reference side must be left or right, got 'top'"):
        monosl.gapflush.measure(sensor, thesis_joint.images[0], reference="top")
    with pytest.raises(monosl.Error, match="no option 'gap_tol'"):
        monosl.gapflush.measure(sensor, thesis_joint.images[0], gap_tol=(4, 0.1))
    with pytest.raises(monosl.Error, match="plane 7 does not exist"):
        monosl.triangulate(sensor, np.zeros((1, 2)), 7)
    with pytest.raises(monosl.Error, match="N×2"):
        monosl.triangulate(sensor, np.zeros((3, 3)), 0)
    with pytest.raises(monosl.Error, match="does not exist"):
        monosl.Sensor.load("/nonexistent/sensor.yaml")
    with pytest.raises(monosl.Error, match="laser colour must be auto, red, green, blue or white, got 'purple'"):
        monosl.stripes.extract(thesis_joint.images[0], laser_colour="purple")
