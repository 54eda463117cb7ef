from typing import Any

import numpy as np
import numpy.typing as npt

from . import Sensor

class Result:
    def __init__(self, data: Any, arrays: dict | None = ...) -> None: ...
    def __getattr__(self, name: str) -> Any: ...
    def fields(self) -> list[str]: ...
    @property
    def arrays(self) -> list[str]: ...
    def to_dict(self) -> dict: ...

class StripesResult(Result):
    status: str
    reason: str
    direction: str
    laser_colour: str
    pieces: list[dict]
    chains: list[dict]
    groups: list[dict]
    centres: npt.NDArray[np.float64]
    centre_pieces: npt.NDArray[np.int32]
    centre_planes: npt.NDArray[np.int32]

class GapFlushResult(Result):
    status: str
    reason: str
    gap_mm: float | None
    flush_mm: float | None
    gap_spread_mm: float
    flush_spread_mm: float
    verdict: str
    distance_mm: float
    images_total: int
    images_used: int
    stripes: list[dict]

class SurfaceResult(Result):
    status: str
    angle_deg: float
    distance_mm: float
    range_mm: float
    rms_mm: float
    frames: list[dict]
    grid: dict | None
    landing: dict | None
    cloud: npt.NDArray[np.float64]
    cloud_planes: npt.NDArray[np.int32]
    cloud_frames: npt.NDArray[np.int32]
    grid_heights: npt.NDArray[np.float64]
    grid_support: npt.NDArray[np.bool_]
    grid_edges: npt.NDArray[np.bool_]

class SlipReading(Result):
    status: str
    frame: int
    slip_mm: float
    event: bool

class CirclesResult(Result):
    circles: list[dict]
    circles_xyr: npt.NDArray[np.float64]

class TrackState(Result):
    found: bool
    x: float
    y: float
    r: float

class IntrinsicsResult(Result):
    camera_matrix: list[list[float]]
    distortion: list[float]
    rms_px: float
    views: list[dict]
    warnings: list[str]

class LaserCalibrationResult(Result):
    planes: list[dict]
    views: list[dict]
    warnings: list[str]
    sensor: Sensor

class Simulation(Result):
    images: list[np.ndarray]
    laser_off: list[np.ndarray | None]
    names: list[str]
    sensor: Sensor
