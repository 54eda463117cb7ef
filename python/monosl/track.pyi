import numpy as np

from ._result import TrackState

class Tracker:
    def __init__(self, *, use_colour: bool = True, use_shape: bool = True, low_threshold: float = 0.5,
                 high_threshold: float = 0.85, min_colour_likeness: float = 0.78, min_rim_support: float = 0.35,
                 min_axis_ratio: float = 0.4, update_period: int = 30, update_rate: float = 0.3, search_scale: float = 2.0,
                 focal_px: float = 0.0) -> None: ...
    def update(self, image: np.ndarray) -> TrackState: ...
    def initialise(self, image: np.ndarray, x: float, y: float, r: float) -> None: ...
