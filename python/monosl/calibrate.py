"""Camera intrinsics and the laser planes."""
from ._monosl import calibrate as _native

intrinsics = _native.intrinsics
laser = _native.laser
