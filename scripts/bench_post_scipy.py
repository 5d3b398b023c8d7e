#!/usr/bin/env python3
"""scipy side of `wetbed bench post`: Delaunay + griddata (linear) of the 5
fields on exactly the points `wetbed bench post --points FILE` wrote, onto
the same 1000 x 100 grid over 0 <= x <= 2, 0 <= y <= 0.2 m.

Prints one JSON object with the median times (ms) of
  delaunay_ms            scipy.spatial.Delaunay(points)
  griddata_ms            scipy.interpolate.griddata(points, 5 fields, grid, 'linear')
  delaunay_griddata_ms   the two together (what the issue compares against)
  interpolator_ms        LinearNDInterpolator(Delaunay(points), 5 fields)(grid):
                         one triangulation shared, the fairest scipy pipeline
"""
import json
import sys
import time

import numpy as np
from scipy.interpolate import LinearNDInterpolator, griddata
from scipy.spatial import Delaunay


def median_ms(fn, repetitions):
    samples = []
    for _ in range(repetitions):
        start = time.perf_counter()
        fn()
        samples.append((time.perf_counter() - start) * 1e3)
    return float(np.median(samples))


def main():
    path = sys.argv[1]
    repetitions = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    points, values = data[:, :2], data[:, 2:7]
    gx, gy = np.meshgrid(np.linspace(0.0, 2.0, 1000), np.linspace(0.0, 0.2, 100))
    delaunay = median_ms(lambda: Delaunay(points), repetitions)
    grid = median_ms(lambda: griddata(points, values, (gx, gy), method="linear"), repetitions)
    shared = median_ms(lambda: LinearNDInterpolator(Delaunay(points), values)(gx, gy), repetitions)
    print(json.dumps({
        "points": int(len(points)),
        "fields": int(values.shape[1]),
        "grid_nodes": int(gx.size),
        "delaunay_ms": delaunay,
        "griddata_ms": grid,
        "delaunay_griddata_ms": delaunay + grid,
        "interpolator_ms": shared,
        "repetitions": repetitions,
    }))


if __name__ == "__main__":
    main()
