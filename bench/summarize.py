#!/usr/bin/env python3
"""Medians and same-run ratios from Google Benchmark JSON output.

Run a benchmark with repetitions and JSON output, then summarize it:

  build/bench/basis_bench --benchmark_repetitions=5 --benchmark_out=basis.json
  build/bench/rng_bench --benchmark_repetitions=5 --benchmark_out=rng.json
  build/bench/sample_bench --benchmark_repetitions=5 --benchmark_out=sample.json
  python3 bench/summarize.py basis.json rng.json sample.json

Every ratio divides two medians measured in the same run, so a noisy shared machine moves
both sides together. Throughput is items_per_second (directions, or skips).
"""
import json
import re
import sys
from collections import defaultdict


def medians(path):
    with open(path) as f:
        data = json.load(f)
    runs = defaultdict(list)
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                runs[b["run_name"]] = [b["items_per_second"]]
            continue
        runs.setdefault(b["run_name"], []).append(b["items_per_second"])
    result = {}
    for name, values in runs.items():
        values = sorted(values)
        result[name] = values[len(values) // 2]
    return data.get("context", {}), result


def split(name):
    """'BM_BasisSimd<float>/8' -> ('BM_BasisSimd<float>', '8')."""
    family, _, arg = name.partition("/")
    return family, arg


def rate(value):
    for unit, scale in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if value >= scale:
            return f"{value / scale:.3g} {unit}/s"
    return f"{value:.3g} /s"


def ratio(value):
    return f"{value:.2g}x" if value < 10 else f"{value:,.0f}x"


def table(title, rows, header):
    print(f"\n{title}")
    widths = [max(len(str(r[i])) for r in rows + [header]) for i in range(len(header))]
    for r in [header] + rows:
        print("  ".join(str(c).rjust(w) for c, w in zip(r, widths)))


def basis_tables(m):
    degrees = sorted({int(split(n)[1]) for n in m if n.startswith("BM_BasisSimd<")})
    rows = []
    for t in ("float", "double"):
        for L in degrees:
            simd = m.get(f"BM_BasisSimd<{t}>/{L}")
            scalar = m.get(f"BM_BasisScalar<{t}>/{L}")
            fused = m.get(f"BM_DensityProposalSimd<{t}>/{L}")
            fused_scalar = m.get(f"BM_DensityProposalScalar<{t}>/{L}")
            if not (simd and scalar):
                continue
            values = (L + 1) ** 2
            rows.append([t, L, rate(scalar), rate(simd), f"{1e9 / (simd * values):.3f}",
                         ratio(simd / scalar), rate(fused) if fused else "-",
                         ratio(fused / fused_scalar) if fused and fused_scalar else "-"])
    if rows:
        table("Basis evaluation (directions/s, medians; ratios from the same run)", rows,
              ["type", "L", "scalar", "SIMD", "ns/value", "SIMD/scalar", "f/g SIMD",
               "f/g SIMD/scalar"])


def rng_tables(m):
    lengths = sorted({int(split(n)[1]) for n in m if n.startswith("BM_XorshiftJump/")})
    rows = []
    for n in lengths:
        step, jump = m.get(f"BM_XorshiftStep/{n}"), m.get(f"BM_XorshiftJump/{n}")
        advance, counter = m.get(f"BM_XorshiftAdvance/{n}"), m.get(f"BM_CounterSkip/{n}")
        rows.append([n, f"{1e9 / step:.1f}", f"{1e9 / jump:.1f}",
                     f"{1e9 / advance:.1f}" if advance else "-",
                     f"{1e9 / counter:.1f}" if counter else "-", ratio(jump / step)])
    if rows:
        table("Skipping n outputs (ns per skip, medians)", rows,
              ["n", "step", "jump", "advance", "counter", "jump speed-up"])
        crossover = next((r[0] for r in rows if float(r[2]) < float(r[1])), None)
        print(f"jumping beats stepping from n = {crossover} on (of the lengths measured)")


def sample_tables(m):
    degrees = sorted({int(n.split("/")[1]) for n in m if n.startswith("BM_SampleEngine/")})
    rows = []
    for L in degrees:
        naive = m.get(f"BM_SampleNaive/{L}")
        row = [L, rate(naive) if naive else "-"]
        for path in ("directions", "mixture", "exact"):
            engine = m.get(f"BM_SampleEngine/{L}/{path}")
            row += [rate(engine) if engine else "-",
                    ratio(engine / naive) if engine and naive else "-"]
        rows.append(row)
    if rows:
        table("Sampling, one thread (samples/s, medians; x = against BM_SampleNaive, same run)",
              rows, ["L", "naive", "directions", "x", "mixture+pdf", "x", "exact", "x"])
        first, last = m.get("BM_SampleEngine/1/directions"), m.get("BM_SampleEngine/16/directions")
        if first and last:
            print(f"direction-only path, L = 16 against L = 1: {last / first:.2f}")
    bakes = sorted(n for n in m if n.startswith("BM_Bake/"))
    if bakes:
        one = next((m[n] for n in bakes if n.split("/")[2] == "1"), None)
        for n in bakes:
            threads = n.split("/")[2]
            speedup = f", {m[n] / one:.2f}x one thread" if one else ""
            print(f"bake L = {n.split('/')[1]}, {threads} thread(s): {rate(m[n])} candidates{speedup}")
    for n in sorted((x for x in m if x.startswith("BM_DensitySetup/")), key=lambda x: int(x.split("/")[1])):
        print(f"density setup L = {n.split('/')[1]}: {1e6 / m[n]:.2f} us")


def main(paths):
    for path in paths:
        context, m = medians(path)
        print(f"{path}: {context.get('host_name', '?')}, {context.get('num_cpus', '?')} CPUs, "
              f"{context.get('mhz_per_cpu', '?')} MHz, {context.get('date', '')}")
        basis_tables(m)
        rng_tables(m)
        sample_tables(m)
        print()


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
