#!/usr/bin/env python3
"""Scans a simulated stepped surface, fits a height grid and plots it with matplotlib.

    PYTHONPATH=build/python python3 examples/plot_height_grid.py [out.png]
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import monosl

out = sys.argv[1] if len(sys.argv) > 1 else "height_grid.png"
sensor = monosl.Sensor.design(image_width=1295, image_height=971, pixel_pitch_um=4.4)
scan = monosl.simulate.render("steps", sensor=sensor, parameters={"frames": 20, "sweep": 12}, render={"supersampling": 1})
poses = [np.array(view["world_from_laser"]) for view in scan.to_dict()["views"]]
result = monosl.surface.measure(sensor, scan.images, scan.laser_off, poses=poses, grid={"cell_mm": 1.0})
grid = result.grid
heights = np.where(result.grid_support, result.grid_heights, np.nan)
extent = [grid["x0_mm"], grid["x0_mm"] + grid["cell_mm"] * (heights.shape[1] - 1),
          grid["y0_mm"], grid["y0_mm"] + grid["cell_mm"] * (heights.shape[0] - 1)]
figure, axes = plt.subplots(figsize=(7, 5))
image = axes.imshow(heights, origin="lower", extent=extent, cmap="viridis")
axes.set_xlabel("x (mm)")
axes.set_ylabel("y (mm)")
axes.set_title(f"{len(scan.images)} scan lines, {len(result.cloud)} points; plane {result.status}")
figure.colorbar(image, label="height (mm)")
figure.savefig(out, dpi=120)
print(f"wrote {out}: {heights.shape[1]}×{heights.shape[0]} nodes")
