from typing import Optional

import numpy as np

from . import Sensor
from ._result import StripesResult

def extract(image: np.ndarray, background: Optional[np.ndarray] = None, sensor: Optional[Sensor] = None, *,
            laser_colour: Optional[str] = None, bayer: Optional[str] = None, estimator: str = "steger",
            direction: Optional[str] = None, use_roi: bool = True, roi_window_fraction: float = 0.5, noise_factor: float = 5.0,
            contrast_fraction: float = 0.2, min_region_area_px: float = 12, stripe_sigma_px: float = 0.0,
            max_dropout_px: int = 8, max_jump_px: float = 2.5, min_piece_length_px: int = 12, polynomial_degree: int = 0,
            max_break_px: int = 60, min_chain_length_px: int = 0, range_margin: float = 0.15,
            alternative_margin: float = 2.0) -> StripesResult: ...
