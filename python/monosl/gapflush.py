"""Gap & flush of car body panels (docs/gapflush.md)."""
from ._monosl import gapflush as _native

measure = _native.measure
