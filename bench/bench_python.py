#!/usr/bin/env python3
"""The cost of calling monosl from Python, and a stream on two threads.

monosl.gapflush.measure on a 5-megapixel frame, timed from Python, against
the measurement's own C++ timer in the same call (its `milliseconds`): the
difference is what the binding adds (argument checks, the zero-copy image
view, the result's conversion). Then a stream of frames measured by a
ThreadPoolExecutor of one and of two threads (the GIL is released).

    PYTHONPATH=build/python python3 bench/bench_python.py [repeats=21]
"""
import statistics
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import monosl


def main():
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 21
    frames = [monosl.simulate.render("gapflush", seed=k + 1, parameters={"gap": 3 + 0.25 * k}, render={"supersampling": 1})
              for k in range(8)]
    sensor = frames[0].sensor
    measure = lambda sim: monosl.gapflush.measure(sensor, sim.images[0])
    measure(frames[0])
    python_ms, cpp_ms = [], []
    for k in range(repeats):
        start = time.perf_counter()
        r = measure(frames[k % 8])
        python_ms.append(1000 * (time.perf_counter() - start))
        cpp_ms.append(r.milliseconds)
        assert r.status == "ok"
    p, c = statistics.median(python_ms), statistics.median(cpp_ms)
    print(f"== monosl.gapflush.measure on a 2590×1942 frame, median of {repeats}")
    print(f"  from Python        {p:7.2f} ms")
    print(f"  the C++ call       {c:7.2f} ms  (its own timer)")
    print(f"  binding overhead   {p - c:7.3f} ms = {100 * (p - c) / c:.1f} %  target ≤ 5 %")

    stream = [frames[k % 8] for k in range(48)]
    rates = {}
    for threads in (1, 2, 1, 2):  # the second pass of each is kept: the first warms caches and allocations
        with ThreadPoolExecutor(threads) as pool:
            list(pool.map(measure, stream[:4]))
            start = time.perf_counter()
            results = list(pool.map(measure, stream))
            rates[threads] = len(stream) / (time.perf_counter() - start)
        assert all(r.status == "ok" for r in results)
    print(f"== a stream of {len(stream)} frames through a ThreadPoolExecutor")
    print(f"  1 thread   {rates[1]:6.1f} frames/s")
    print(f"  2 threads  {rates[2]:6.1f} frames/s  ({rates[2] / rates[1]:.2f}×)  target ≥ 1.8×")


if __name__ == "__main__":
    main()
