"""Long calls release the GIL: a stream of frames measured on two threads runs faster than on one."""
import os
import time
from concurrent.futures import ThreadPoolExecutor

import pytest

import monosl
from conftest import joint


@pytest.mark.skipif((os.cpu_count() or 1) < 2, reason="needs two cores")
def test_two_threads_measure_faster_than_one():
    frames = [joint(gap=3.0 + 0.5 * k, seed=k + 1) for k in range(4)]
    stream = [f for f in frames for _ in range(4)]
    measure = lambda sim: monosl.gapflush.measure(sim.sensor, sim.images[0], sim.laser_off[0])
    measure(stream[0])
    start = time.perf_counter()
    one = [measure(s) for s in stream]
    one_thread = time.perf_counter() - start
    with ThreadPoolExecutor(2) as pool:
        start = time.perf_counter()
        two = list(pool.map(measure, stream))
        two_threads = time.perf_counter() - start
    assert [r.to_dict()["gap_mm"] for r in one] == [r.to_dict()["gap_mm"] for r in two]
    assert all(r.status == "ok" for r in two)
    assert one_thread / two_threads > 1.3, f"one thread {one_thread:.3f} s, two {two_threads:.3f} s"
