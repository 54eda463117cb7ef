from typing import Optional, Sequence, Union

import numpy as np

from . import Sensor
from ._result import SurfaceResult

def measure(sensor: Sensor, images: Union[np.ndarray, Sequence[np.ndarray]],
            backgrounds: Union[None, np.ndarray, Sequence[np.ndarray]] = None, poses: Optional[Sequence[np.ndarray]] = None,
            reference_axis: Sequence[float] = (0.0, 0.0, 1.0), check_working_range: bool = True,
            grid: Union[None, bool, dict] = None, landing: Union[None, bool, dict] = None, stripes: Optional[dict] = None,
            names: Sequence[str] = ()) -> SurfaceResult: ...
