"""monosl: measuring the 3D world with one camera and one multi-line laser.

Images are numpy arrays (uint8 or uint16, H×W or H×W×C in OpenCV's BGR
order), used without a copy when C-contiguous. Results are objects with
attributes and ``to_dict()``, which gives exactly the command line's JSON
object. Bad input raises ``monosl.Error`` (a ``ValueError``) with the command
line's one-line message. Long calls release the GIL.

    import monosl
    sim = monosl.simulate.render("gapflush", parameters={"gap": 4.2})
    result = monosl.gapflush.measure(sim.sensor, sim.images[0], sim.laser_off[0])
    print(result.gap_mm, result.flush_mm, result.status)
"""
from ._monosl import Error, Sensor, __version__, read_image, triangulate, write_image
from . import calibrate, circles, gapflush, simulate, slip, stripes, surface, track

__all__ = ["Error", "Sensor", "__version__", "calibrate", "circles", "gapflush", "read_image", "simulate", "slip", "stripes",
           "surface", "track", "triangulate", "write_image"]
