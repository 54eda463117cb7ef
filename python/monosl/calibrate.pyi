from typing import Optional, Sequence, Union

import numpy as np

from . import Sensor
from ._result import IntrinsicsResult, LaserCalibrationResult

def intrinsics(images: Union[np.ndarray, Sequence[np.ndarray]], chessboard: Optional[tuple[int, int]] = None,
               circles: Optional[tuple[int, int]] = None, square_mm: float = 25.0, asymmetric: bool = False,
               names: Sequence[str] = (), min_views: int = 3, max_view_rms_px: float = 1.0) -> IntrinsicsResult: ...
def laser(camera: Union[str, Sensor, IntrinsicsResult], images: Union[np.ndarray, Sequence[np.ndarray]],
          backgrounds: Union[None, np.ndarray, Sequence[np.ndarray]] = None, chessboard: Optional[tuple[int, int]] = None,
          circles: Optional[tuple[int, int]] = None, rectangle: Optional[tuple[float, float]] = None, square_mm: float = 25.0,
          asymmetric: bool = False, lines: int = 0, names: Sequence[str] = ()) -> LaserCalibrationResult: ...
