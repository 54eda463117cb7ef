import numpy as np

from ._result import TrackState

class Tracker:
    def __init__(self, *, use_colour: bool = True, use_shape: bool = True, low_threshold: float = 0.5,
                 high_threshold: float = 0.85, update_period: int = 30, update_rate: float = 0.3, search_scale: float = 2.0,
                 sectors: int = 16, focal_px: float = 0.0) -> None: ...
    def update(self, image: np.ndarray) -> TrackState: ...
    def initialise(self, image: np.ndarray, x: float, y: float, r: float) -> None: ...
