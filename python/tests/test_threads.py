"""Long calls release the GIL: two threads measure at the same time.

While one thread is inside a measurement the other starts its own, so the
measurements' own C++ times (each result's `milliseconds`) add up to more
than the wall time of the whole stream. Were the GIL held, they would run
one after the other and add up to less. This holds on a loaded machine too;
the speed-up itself on two cores is measured in bench/bench_python.py.
"""
import time
from concurrent.futures import ThreadPoolExecutor

import monosl
from conftest import joint


def test_two_threads_measure_at_the_same_time():
    frames = [joint(gap=3.0 + 0.5 * k, seed=k + 1) for k in range(4)]
    stream = [f for f in frames for _ in range(3)]
    measure = lambda sim: monosl.gapflush.measure(sim.sensor, sim.images[0], sim.laser_off[0])
    one = [measure(s) for s in stream]
    with ThreadPoolExecutor(2) as pool:
        start = time.perf_counter()
        two = list(pool.map(measure, stream))
        wall_ms = 1000 * (time.perf_counter() - start)
    assert [r.to_dict()["gap_mm"] for r in one] == [r.to_dict()["gap_mm"] for r in two]
    assert all(r.status == "ok" for r in two)
    inside_ms = sum(r.milliseconds for r in two)
    assert inside_ms > 1.2 * wall_ms, f"{inside_ms:.0f} ms of measuring in {wall_ms:.0f} ms: the calls did not overlap"
