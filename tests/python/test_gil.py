"""The GIL is released while the engine samples: two Python threads sampling at once, each with
its own sampler on one engine thread, take well under twice one thread's time (on a machine
with two cores or more; CTest runs this file alone)."""
import os
import threading
import time

import numpy as np
import pytest
import shs

COUNT = 1 << 22


def run(samplers, density):
    outs = [(np.empty((COUNT, 3), np.float32), np.empty(COUNT, np.float32)) for _ in samplers]
    threads = [threading.Thread(target=s.sample_into, args=(density, d, p))
               for s, (d, p) in zip(samplers, outs)]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return time.perf_counter() - start


@pytest.mark.skipif(len(os.sched_getaffinity(0)) < 2, reason="needs two cores")
def test_two_threads_sample_at_once():
    sequences = shs.bake(degree=6, candidates=1 << 16)
    c = np.zeros(49)
    c[0], c[2], c[6] = 1.0, 0.7, 0.3
    density = shs.Density(sequences, c, mode="exact", proposal="lobes")
    run([shs.Sampler(sequences, 0)], density)  # warm up: pages, Z+
    one = min(run([shs.Sampler(sequences, k)], density) for k in range(7))
    two = min(run([shs.Sampler(sequences, 2 * k), shs.Sampler(sequences, 2 * k + 1)], density)
              for k in range(7))
    assert two < 1.5 * one, f"one thread {one:.3f} s, two at once {two:.3f} s"


def test_one_sampler_in_two_threads_is_an_error_not_a_race():
    sequences = shs.bake(degree=4, candidates=1 << 12)
    c = np.zeros(25)
    c[0], c[2] = 1.0, 0.9
    density = shs.Density(sequences, c, mode="exact", proposal="lobes")
    sampler = shs.Sampler(sequences)
    busy = threading.Thread(target=sampler.sample, args=(density, 1 << 24))
    busy.start()
    time.sleep(0.05)  # the first call takes seconds; this one comes while it runs
    with pytest.raises(ValueError, match="in use by another thread"):
        sampler.sample(density, 10)
    busy.join()
    assert sampler.counters["samples"] == 1 << 24
