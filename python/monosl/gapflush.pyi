from typing import Optional, Sequence, Union

import numpy as np

from . import Sensor
from ._result import GapFlushResult

def measure(sensor: Sensor, images: Union[np.ndarray, Sequence[np.ndarray]],
            backgrounds: Union[None, np.ndarray, Sequence[np.ndarray]] = None, *, reference: str = "left", edge: str = "sharp",
            edge_radius_mm: float = 0.0, surface_window_mm: float = 12.0, edge_exclusion_mm: float = 0.4,
            min_panel_length_mm: float = 2.0, min_stripes: int = 2, outlier_mm: float = 0.03, max_spread_mm: float = 0.12,
            check_working_range: bool = True, saturation_limit: float = 0.3,
            gap_tolerance: Optional[tuple[float, float]] = None, flush_tolerance: Optional[tuple[float, float]] = None,
            stripes: Optional[dict] = None) -> GapFlushResult: ...
