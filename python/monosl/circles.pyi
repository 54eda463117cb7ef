import numpy as np

from ._result import CirclesResult

def detect(image: np.ndarray, *, min_radius_px: float = 5.0, max_radius_px: float = 0.0, blur_sigma_px: float = 1.0,
           canny_low: float = 25.0, canny_high: float = 60.0, complete_quotient: float = 0.8, corner_epsilon_px: float = 1.5,
           max_arc_turn_deg: float = 75.0, min_arc_points: int = 12, max_arc_rms_px: float = 1.0,
           min_candidate_support: float = 0.4, min_score: float = 0.4, min_arc_share: float = 0.25,
           min_axis_ratio: float = 0.9, refine: bool = True, half_size_candidates: bool = False) -> CirclesResult: ...
