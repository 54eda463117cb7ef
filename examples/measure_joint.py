#!/usr/bin/env python3
"""Measures the gap and flush of a simulated joint, and compares them with the truth.

    PYTHONPATH=build/python python3 examples/measure_joint.py [gap_mm] [flush_mm]
"""
import sys

import monosl

gap, flush = (float(a) for a in (sys.argv[1:3] if len(sys.argv) > 2 else (4.2, 0.7)))
sim = monosl.simulate.render("gapflush", parameters={"gap": gap, "flush": flush})
result = monosl.gapflush.measure(sim.sensor, sim.images[0], sim.laser_off[0], gap_tolerance=(gap, 0.05))
truth = sim.to_dict()
print(f"status {result.status}, verdict {result.verdict}")
print(f"gap   {result.gap_mm:.4f} mm  (true {truth['gap_mm']:.4f}, error {1000 * (result.gap_mm - truth['gap_mm']):+.1f} µm)")
print(f"flush {result.flush_mm:+.4f} mm  (true {truth['flush_mm']:+.4f}, error {1000 * (result.flush_mm - truth['flush_mm']):+.1f} µm)")
for stripe in result.stripes:
    print(f"  line {stripe['plane']}: gap {stripe['gap_mm']:.4f} flush {stripe['flush_mm']:+.4f}{'' if stripe['used'] else '  (not used: ' + stripe['note'] + ')'}")
