"""Slippage sensing for a robot gripper."""
from ._monosl import slip as _native

SlipTracker = _native.SlipTracker
