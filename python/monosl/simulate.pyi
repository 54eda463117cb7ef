from typing import Optional, Union

from . import Sensor
from ._result import Simulation

def render(scene: Union[str, dict], sensor: Optional[Sensor] = None, seed: int = 1, parameters: dict = {},
           render: dict = {}) -> Simulation: ...
