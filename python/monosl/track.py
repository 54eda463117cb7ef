"""Colour + shape tracking of a round object."""
from ._monosl import track as _native

Tracker = _native.Tracker
