"""Laser stripe extraction: sub-pixel centres, ends, which laser line each stripe is."""
from ._monosl import stripes as _native

extract = _native.extract
