"""Circular object detection (CCDA) with sub-pixel refinement."""
from ._monosl import circles as _native

detect = _native.detect
