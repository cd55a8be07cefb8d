#!/usr/bin/env python3
"""Tables of bench/proposal_bench's JSON: per degree, acceptance, samples/s and setup of
each proposal, and the fresh-vector cost per vector with the ratios the issue sets targets on.

usage: proposal_report.py RUN.json > bench/results/proposal_bench.md
"""
import json
import sys


def main():
    data = json.load(open(sys.argv[1]))
    # Medians where the run repeated (--benchmark_repetitions), else the single run.
    runs = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            if b.get("aggregate_name") == "median":
                runs[b["run_name"]] = b
        elif b.get("run_name", b["name"]) not in runs or b.get("repetitions", 1) == 1:
            runs.setdefault(b.get("run_name", b["name"]), b)
    ctx = data["context"]
    print("# Exact mode's proposals: signed lobes, kernel mixture, certified bound\n")
    reps = max(b.get("repetitions", 1) for b in data["benchmarks"])
    print(f"`bench/proposal_bench` on {ctx.get('num_cpus')} x {ctx.get('mhz_per_cpu')} MHz "
          f"(the 2-core AVX-512 VM), {ctx.get('date')}; one thread, float samples; medians of "
          f"{reps} repetitions. \"auto chose\" is the share of vectors for which `auto` chose "
          "the kernel mixture / the bound. Reproduce: `build/bench/proposal_bench "
          "--benchmark_min_time=0.3 --benchmark_repetitions=3 --benchmark_out=run.json` then "
          "`bench/proposal_report.py run.json`.\n")
    for family in ("heat", "random"):
        print(f"## BM_Proposal, {family}: exact mode, one density\n")
        print("| L | acceptance lobes | kernels | bound | samples/s lobes | kernels | bound | auto | "
              "setup us lobes | kernels | bound | auto | Z+ us | auto chose |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        kinds = ("lobes", "kernels", "bound", "auto")
        for degree in (4, 8, 12, 16, 20, 24):
            r = {k: runs.get(f"BM_Proposal/{k}/{family}/{degree}") for k in kinds}
            if not all(r.values()):
                continue
            ips = {k: r[k]["items_per_second"] for k in r}
            print(f"| {degree} | {r['lobes']['acceptance']:.3f} | {r['kernels']['acceptance']:.3f} | "
                  f"{r['bound']['acceptance']:.3f} | "
                  + " | ".join(f"{ips[k] / 1e6:.2f} M" for k in kinds) + " | "
                  + " | ".join(f"{r[k]['setup_us']:.1f}" for k in kinds) + " | "
                  f"{r['lobes']['zplus_us']:.0f} | "
                  f"{r['auto']['kernels']:.2f} / {r['auto'].get('bound', 0):.2f} |")
        print()
        for output in ("directions", "pdf"):
            print(f"## BM_FreshVector, {family}, {output}: us per vector (exact mode)\n")
            print("| L | S | lobes | kernels | bound | auto | best | auto / best | auto chose |")
            print("|---|---|---|---|---|---|---|---|---|")
            for degree in (4, 8, 12, 16, 20, 24):
                for count in (16, 256, 4096):
                    r = {k: runs.get(f"BM_FreshVector/{k}/{family}/{degree}/{count}/{output}")
                         for k in kinds}
                    if not all(r.values()):
                        continue
                    us = {k: r[k]["real_time"] / 1e3 for k in r}  # ns per iteration
                    best = min(("lobes", "kernels", "bound"), key=lambda k: us[k])
                    print(f"| {degree} | {count} | "
                          + " | ".join(f"{us[k]:.1f}" for k in kinds)
                          + f" | {best} | {us['auto'] / us[best]:.2f} | "
                          f"{r['auto']['kernels']:.2f} / {r['auto'].get('bound', 0):.2f} |")
            print()


if __name__ == "__main__":
    main()
