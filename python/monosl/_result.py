"""The result classes of monosl: a measurement's values as attributes (the
command line's JSON keys), its arrays as numpy attributes, ``to_dict()``."""
import copy


class Result:
    """A result: ``to_dict()`` is the command line's JSON object; its keys
    and the numpy arrays listed in ``arrays`` are attributes."""

    def __init__(self, data, arrays=None):
        self._data = data
        self._arrays = dict(arrays or {})

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        if name in self._arrays:
            return self._arrays[name]
        if isinstance(self._data, dict) and name in self._data:
            return self._data[name]
        raise AttributeError(f"{type(self).__name__} has no attribute {name!r}; it has {', '.join(self.fields())}")

    def fields(self):
        """The names of the attributes: the JSON keys, then the arrays."""
        keys = list(self._data) if isinstance(self._data, dict) else []
        return keys + list(self._arrays)

    @property
    def arrays(self):
        """The names of the numpy attributes."""
        return list(self._arrays)

    def to_dict(self):
        """The command line's JSON object for this result (a copy)."""
        return copy.deepcopy(self._data)

    def __dir__(self):
        return sorted(set(super().__dir__()) | set(self.fields()))

    def __repr__(self):
        status = self._data.get("status") if isinstance(self._data, dict) else None
        return f"<monosl.{type(self).__name__}{' ' + status if status else ''}>"


class StripesResult(Result):
    """Laser stripes of a frame: status, pieces, chains, groups; centres (N×2), centre_pieces, centre_planes (N)."""


class GapFlushResult(Result):
    """Gap & flush of a joint: status, gap_mm, flush_mm, verdict, per-stripe values (docs/gapflush.md)."""


class SurfaceResult(Result):
    """A surface: plane, frames, grid, landing; cloud (N×3), cloud_planes, cloud_frames, grid_heights, grid_support, grid_edges."""


class SlipReading(Result):
    """One frame of slip sensing, as a line of ``monosl slip --json``."""


class CirclesResult(Result):
    """Circles found, best first: circles (dicts), circles_xyr (N×3: x, y, radius)."""


class TrackState(Result):
    """One frame of tracking, as a line of ``monosl track --json``."""


class IntrinsicsResult(Result):
    """Camera intrinsics: camera_matrix, distortion, rms_px, views, coverage, warnings."""


class LaserCalibrationResult(Result):
    """Laser calibration: planes, views, tilt_spread_deg, warnings; sensor (the calibrated monosl.Sensor)."""


class Simulation(Result):
    """A rendered simulation: images, laser_off, names, sensor; to_dict() is truth.json."""
