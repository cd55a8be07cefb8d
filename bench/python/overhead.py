#!/usr/bin/env python3
"""What the Python bindings cost: Sampler.sample_into of 2^20 samples into separate (n, 3) and
(n,) arrays and Sampler.sample (views of one record array), against one C++ Sampler::Sample of
the same count, stream, set and density into records, and into split arrays (the overload
sample_into calls), measured in this process, interleaved, medians of --repeats. Writes
bench/results/python_overhead.json.

    PYTHONPATH=build/python python3 bench/python/overhead.py
"""
import argparse
import json
import os
import statistics
import time

import numpy as np
import shs

HERE = os.path.dirname(os.path.abspath(__file__))
PROBE = "/usr/share/blender/datafiles/studiolights/world/forest.exr"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=1 << 20)
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--degree", type=int, default=8)
    parser.add_argument("--out", default=os.path.join(HERE, "..", "results", "python_overhead.json"))
    args = parser.parse_args()

    sequences = shs.bake(degree=args.degree, candidates=1 << 18)
    coeffs = shs.project(PROBE, degree=args.degree)
    results = {"count": args.count, "degree": args.degree, "probe": os.path.basename(PROBE),
               "simd": shs.simd_target(), "repeats": args.repeats, "cases": []}
    for mode, proposal in (("mixture", "lobes"), ("mixture", "tent"), ("exact", "lobes"),
                           ("exact", "bound")):
        density = shs.Density(sequences, coeffs, mode=mode, proposal=proposal,
                              expected_samples=args.count)
        dirs = np.empty((args.count, 3), np.float32)
        pdf = np.empty(args.count, np.float32)
        times = {"cpp": [], "cpp_split": [], "sample_into": [], "sample": []}
        for r in range(args.repeats):
            # Every variant takes the same stream's first count samples.
            times["cpp"].append(shs._baseline_seconds(density, args.count, stream=r))
            times["cpp_split"].append(
                shs._baseline_seconds(density, args.count, stream=r, split=True))
            sampler = shs.Sampler(sequences, r)
            start = time.perf_counter()
            sampler.sample_into(density, dirs, pdf)
            times["sample_into"].append(time.perf_counter() - start)
            sampler = shs.Sampler(sequences, r)
            start = time.perf_counter()
            sampler.sample(density, args.count)
            times["sample"].append(time.perf_counter() - start)
        median = {k: statistics.median(v) for k, v in times.items()}
        case = {"mode": mode, "proposal": proposal,
                "items_per_second": {k: args.count / v for k, v in median.items()},
                "sample_into_over_cpp": median["sample_into"] / median["cpp"],
                "sample_into_over_cpp_split": median["sample_into"] / median["cpp_split"],
                "sample_over_cpp": median["sample"] / median["cpp"]}
        results["cases"].append(case)
        print(f"{mode:8s} {proposal:6s} C++ {case['items_per_second']['cpp'] / 1e6:7.1f} M/s  "
              f"sample_into {case['sample_into_over_cpp']:.3f}x the time "
              f"({case['sample_into_over_cpp_split']:.3f}x C++ split)  "
              f"sample {case['sample_over_cpp']:.3f}x")
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out + ".tmp", "w") as f:
        json.dump(results, f, indent=1)
    os.replace(args.out + ".tmp", args.out)


if __name__ == "__main__":
    main()
