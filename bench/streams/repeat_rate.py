#!/usr/bin/env python3
"""Repeat rate of `shs sample`: repeated directions / N, for N = 2^12 .. 2^22.

Usage: repeat_rate.py SHS SEQUENCES COEFFS [--mode exact|mixture] [--consumers C]
                      [--split partition|stream] [--threads T] [--min 12] [--max 22]

One consumer: one `shs sample --count N`. With --consumers C the N samples come from C runs of
N / C each: `--partition i/C` (split=partition) or, as consumers did before partitions existed,
`--stream i` (split=stream). A direction repeats when its (x, y, z) float32 record equals an
earlier one exactly. Prints a Markdown table and writes nothing else.
"""
import argparse
import os
import struct
import subprocess
import sys
import tempfile


def records(path):
    with open(path, "rb") as f:
        data = f.read()
    return [data[i:i + 12] for i in range(0, len(data), 16)]


def run(args, n, consumer, tmp):
    out = os.path.join(tmp, f"s{consumer}.f32")
    count = n // args.consumers
    cmd = [args.shs, "sample", "--sequences", args.sequences, "--coeffs", args.coeffs,
           "--count", str(count), "--mode", args.mode, "--format", "f32", "--out", out,
           "--threads", str(args.threads)]
    if args.consumers > 1:
        if args.split == "partition":
            cmd += ["--partition", f"{consumer}/{args.consumers}"]
        else:
            cmd += ["--stream", str(consumer)]
    subprocess.run(cmd, check=True, stderr=subprocess.DEVNULL)
    return records(out)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("shs")
    p.add_argument("sequences")
    p.add_argument("coeffs")
    p.add_argument("--mode", default="exact")
    p.add_argument("--consumers", type=int, default=1)
    p.add_argument("--split", default="partition", choices=["partition", "stream"])
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--min", type=int, default=12)
    p.add_argument("--max", type=int, default=22)
    args = p.parse_args()
    print(f"| N | repeated | rate |  ({args.mode}, {args.consumers} consumer(s), {args.split})")
    print("|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for bits in range(args.min, args.max + 1):
            n = 1 << bits
            seen = set()
            total = 0
            for consumer in range(args.consumers):
                r = run(args, n, consumer, tmp)
                total += len(r)
                seen.update(r)
            repeated = total - len(seen)
            print(f"| 2^{bits} | {repeated} | {repeated / total:.4g} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
