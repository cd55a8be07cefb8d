#!/usr/bin/env python3
"""An example study from Python: the RMSE of an irradiance estimate against sample count for each
mode and proposal, and throughput against threads, plotted with matplotlib.

The radiance is f+ of a real probe projected to degree 8 (the band-limited environment a
renderer would sample); the irradiance at a normal n, E(n) = int f+(w) max(0, n . w) dw, is
estimated from N samples as mean(f+(w) max(0, n . w) / pdf(w)) and compared with E(n) by
quadrature, over 24 normals and 16 independent streams. Paper mode's "pdf" is not its samples'
density, so its estimate is biased: its RMSE stops falling. Writes
bench/results/python_convergence.{json,png}.

    PYTHONPATH=build/python python3 bench/python/convergence.py
"""
import argparse
import json
import os
import threading
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import shs  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
WORLD = "/usr/share/blender/datafiles/studiolights/world"
CASES = [("exact", "lobes"), ("exact", "bound"), ("exact", "kernels"), ("mixture", "lobes"),
         ("mixture", "tent"), ("mixture", "kernels"), ("paper", "lobes")]


def fibonacci_sphere(n):
    k = np.arange(n) + 0.5
    z = 1 - 2 * k / n
    phi = np.pi * (1 + 5**0.5) * k
    r = np.sqrt(1 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def reference_irradiance(density, normals, nodes=1 << 18):
    """E(n) by a Fibonacci-lattice quadrature of f+ max(0, n . w) (equal weights 4 pi / N)."""
    w = fibonacci_sphere(nodes)
    f_plus = np.maximum(density.evaluate(w), 0)
    return (np.maximum(normals @ w.T, 0) * f_plus).sum(axis=1) * 4 * np.pi / nodes


def rmse_curve(density, normals, truth, counts, streams):
    """Relative RMSE of the estimate at each count, over normals and streams (prefixes of
    each stream's samples)."""
    errors = np.zeros(len(counts))
    for stream in range(streams):
        dirs, pdf = shs.sample_parallel(density, counts[-1], stream=stream, dtype=np.float64)
        weight = np.maximum(density.evaluate(dirs), 0) / pdf  # f+ / pdf
        terms = np.maximum(normals @ dirs.T, 0) * weight  # (normals, samples)
        sums = np.cumsum(terms, axis=1)
        estimates = sums[:, np.array(counts) - 1] / np.array(counts)
        errors += (((estimates - truth[:, None]) / truth[:, None]) ** 2).mean(axis=0)
    return np.sqrt(errors / streams)


def python_threads_rate(sequences, density, threads, count):
    """Samples per second with `threads` Python threads, each its own partition's sampler."""
    outs = [(np.empty((count, 3), np.float32), np.empty(count, np.float32)) for _ in range(threads)]
    samplers = [shs.Sampler(sequences, 0, partition=(i, threads)) for i in range(threads)]
    workers = [threading.Thread(target=s.sample_into, args=(density, d, p))
               for s, (d, p) in zip(samplers, outs)]
    start = time.perf_counter()
    for t in workers:
        t.start()
    for t in workers:
        t.join()
    return threads * count / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--probe", default=f"{WORLD}/forest.exr")
    parser.add_argument("--degree", type=int, default=8)
    parser.add_argument("--streams", type=int, default=16)
    parser.add_argument("--max-count", type=int, default=1 << 14)
    parser.add_argument("--out", default=os.path.join(HERE, "..", "results", "python_convergence"))
    args = parser.parse_args()

    sequences = shs.bake(degree=args.degree, candidates=1 << 20, kernel_candidates=1 << 22)
    coeffs = shs.project(args.probe, degree=args.degree)
    normals = fibonacci_sphere(24)
    counts = [int(c) for c in np.unique(np.geomspace(16, args.max_count, 11).astype(int))]
    truth = reference_irradiance(shs.Density(sequences, coeffs, mode="exact"), normals)
    result = {"probe": os.path.basename(args.probe), "degree": args.degree,
              "streams": args.streams, "normals": len(normals), "counts": counts,
              "simd": shs.simd_target(), "rmse": {}, "threads": {}}
    for mode, proposal in CASES:
        density = shs.Density(sequences, coeffs, mode=mode, proposal=proposal,
                              expected_samples=args.max_count)
        name = f"{mode} {proposal}"
        result["rmse"][name] = list(rmse_curve(density, normals, truth, counts, args.streams))
        print(f"{name:16s} RMSE at {counts[-1]}: {result['rmse'][name][-1]:.5f}")

    cores = len(os.sched_getaffinity(0))
    thread_counts = sorted({1, 2, cores} | set(range(1, cores + 1, max(1, cores // 4))))
    count = 1 << 21
    for mode, proposal in (("exact", "bound"), ("mixture", "tent")):
        density = shs.Density(sequences, coeffs, mode=mode, proposal=proposal,
                              expected_samples=count)
        engine, python = [], []
        for t in thread_counts:
            engine.append(max(count / timed(lambda: shs.sample_parallel(density, count, threads=t))
                              for _ in range(3)))
            python.append(max(python_threads_rate(sequences, density, t, count // t)
                              for _ in range(3)))
        result["threads"][f"{mode} {proposal}"] = {"threads": thread_counts,
                                                    "sample_parallel": engine,
                                                    "python_threads": python}
        print(f"{mode} {proposal}: sample_parallel {[round(r / 1e6, 1) for r in engine]} M/s, "
              f"Python threads {[round(r / 1e6, 1) for r in python]} M/s")

    plot(result, args.out + ".png")
    with open(args.out + ".json.tmp", "w") as f:
        json.dump(result, f, indent=1)
    os.replace(args.out + ".json.tmp", args.out + ".json")


def timed(call):
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def plot(result, path):
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 4.8))
    for name, curve in result["rmse"].items():
        left.loglog(result["counts"], curve, marker="o", ms=3, label=name,
                    linestyle="--" if name.startswith("paper") else "-")
    c = np.array(result["counts"], dtype=float)
    left.loglog(c, result["rmse"]["exact lobes"][0] * np.sqrt(c[0] / c), color="gray", lw=0.8,
                label="1 / sqrt(N)")
    left.set_xlabel("samples per estimate")
    left.set_ylabel("relative RMSE of irradiance")
    left.set_title(f"{result['probe']}, degree {result['degree']}: "
                   f"{result['normals']} normals x {result['streams']} streams")
    left.legend(fontsize=8)
    for name, r in result["threads"].items():
        right.plot(r["threads"], np.array(r["sample_parallel"]) / 1e6, marker="o",
                   label=f"{name}: sample_parallel")
        right.plot(r["threads"], np.array(r["python_threads"]) / 1e6, marker="s", linestyle="--",
                   label=f"{name}: Python threads")
    right.set_xlabel("threads")
    right.set_ylabel("M samples / s (float, with pdf)")
    right.set_title(f"throughput ({result['simd']})")
    right.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)


if __name__ == "__main__":
    main()
