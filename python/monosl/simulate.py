"""The virtual sensor: ray-cast scenes with their ground truth."""
from ._monosl import simulate as _native

render = _native.render
