"""Plane angle and distance, fused scans, a height grid, a landing-site verdict."""
from ._monosl import surface as _native

measure = _native.measure
