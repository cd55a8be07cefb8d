#!/usr/bin/env python3
"""The speed/accuracy trade as Markdown tables and PNG plots.

  build/bench/trade_bench --benchmark_repetitions=3 --benchmark_min_time=0.2 \\
      --benchmark_out=trade_bench.json
  build/bench/trade_accuracy --out trade_accuracy.json
  python3 bench/trade_report.py trade_bench.json trade_accuracy.json --out bench/results

writes OUT/trade.md and OUT/{speed_vs_degree,speed_vs_accuracy,fresh_vector,acceptance}.png
(matplotlib: Debian's python3-matplotlib; without it only the Markdown is written). Speeds
are medians over repetitions; every ratio divides two medians of the same run.
"""
import argparse
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from summarize import medians, rate  # noqa: E402

METHODS = ["naive", "engine_mixture", "engine_exact", "engine_kernels", "engine_tent",
           "engine_bound", "tabulated", "alias", "bilinear", "hierarchical", "rejection"]


# One colour per method (tab20 has enough for all of them; the default cycle repeats at 10).
def style(method):
    import matplotlib
    return {"color": matplotlib.colormaps["tab20"](METHODS.index(method) % 20), "marker": "o"}


def fmt(value, digits=2):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-"
    if value == 0:
        return "0"
    if abs(value) >= 0.01 and abs(value) < 1000:
        return f"{value:.{digits}g}" if abs(value) < 1 else f"{value:.{digits + 1}g}"
    return f"{value:.{digits}g}"


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def speed_section(m):
    out = []
    degrees = sorted({int(n.split("/")[2]) for n in m if n.startswith("BM_Throughput/")})
    for kind in ("pdf", "directions"):
        rows = []
        for method in METHODS:
            row = [method]
            for L in degrees:
                value = m.get(f"BM_Throughput/{method}/{L}/{kind}")
                naive = m.get(f"BM_Throughput/naive/{L}/{kind}")
                row.append(f"{rate(value)} ({value / naive:.2g}x)" if value and naive else "-")
            rows.append(row)
        what = "with pdf" if kind == "pdf" else "directions only"
        out.append(f"\n**Steady-state throughput, {what}** (samples/s, one thread; in brackets "
                   "against naive at the same L, same run)\n\n")
        out.append(table(["method"] + [f"L = {L}" for L in degrees], rows))
    fresh = sorted({(int(n.split("/")[2]), int(n.split("/")[3]))
                    for n in m if n.startswith("BM_FreshVector/")})
    for L in sorted({L for L, _ in fresh}):
        counts = sorted({s for l2, s in fresh if l2 == L})
        rows = []
        for method in METHODS:
            row = [method]
            for S in counts:
                value = m.get(f"BM_FreshVector/{method}/{L}/{S}")
                row.append(f"{S / value * 1e6:.3g} us" if value else "-")
            rows.append(row)
        out.append(f"\n**Fresh vector, L = {L}**: time for a new coefficient vector (setup "
                   "included) and S samples with pdf\n\n")
        out.append(table(["method"] + [f"S = {S}" for S in counts], rows))
    scaling = {}
    for n, v in m.items():
        if n.startswith("BM_Scaling/"):
            _, what, threads = n.split("/")[:3]
            scaling.setdefault(what, {})[int(threads.split("/")[0])] = v
    if scaling:
        rows = []
        for what, by in sorted(scaling.items()):
            one = by.get(1)
            for t in sorted(by):
                rows.append([what, t, rate(by[t]), f"{by[t] / one:.2f}x" if one else "-"])
        out.append("\n**Scaling** (engine, L = 8: SampleParallel, 2^22 samples with pdf; bake, "
                   "2^17 candidates per lobe; real time)\n\n")
        out.append(table(["work", "threads", "items/s", "vs 1 thread"], rows))
    return "".join(out)


def accuracy_section(acc):
    out = []
    s = acc["settings"]
    rows = [r for r in acc["rows"] if r["density"] == "lobe" and r["knob"] in ("default", "degree")]
    header = ["method", "L", "samples/s", "setup", "chi2 p (own pdf)", "chi2 p (target)",
              "TV to target (floor)", "TV of pdf", "rel. RMSE, equal count",
              "equal time", "equal time, fresh vector", "bytes held"]

    def est(r, key):
        e = r.get(key)
        if e:
            return f"{fmt(e['rmse'])} ({e['samples']:.0f})"
        # No closed form where f < 0 in places; else the setup alone overran the budget.
        return "-" if r["density"] != "lobe" else "no sample"

    def row(r, label=None):
        chi_own = r.get("chi2_own")
        return [label or r["method"], r["degree"], rate(r["rate"]),
                f"{r['setup_seconds'] * 1e6:.3g} us",
                fmt(chi_own["p"]) if chi_own else "(no pdf)", fmt(r["chi2_target"]["p"]),
                f"{fmt(r['tv_target'])} ({fmt(r['tv_floor'])})",
                fmt(r.get("tv_model")) if "tv_model" in r else "-",
                est(r, "equal_count"), est(r, "equal_time"), est(r, "equal_time_fresh"),
                f"{r['memory_bytes'] / 1024:.0f} KiB"]

    out.append(
        f"\n**Accuracy** on the sharp oblique lobe (`KernelLobe`), {s['fit_samples']:.0f} samples "
        f"for the fit (a quarter at L = 16), RMSE of the irradiance estimate relative to its "
        f"closed form over {s['runs']} runs of {s['run_samples']:.0f} samples (equal count) or "
        f"of {s['run_seconds'] * 1e6:.0f} us of sampling (equal time; fresh: the vector's setup "
        "comes out of the same budget; \"no sample\": the setup alone overran it). In brackets: "
        "samples per estimate.\n\n")
    out.append(table(header, [row(r) for r in sorted(
        rows, key=lambda r: (r["degree"], METHODS.index(r["method"])))]))
    knobs = [r for r in acc["rows"]
             if r["knob"] not in ("default", "degree") or r["density"] != "lobe"]
    labels = [f"{r['method']}, " + ("random density" if r["density"] == "random" else knob_label(r))
              for r in knobs]
    out.append("\n**Knobs** (L = 8; defaults: pool 2^21 candidates per lobe, float, counter "
               "generator, resolution 4, depth 6, tent R = 12)\n\n")
    out.append(table(["configuration"] + header[1:] + ["reuses"],
                     [row(r, label) + [f"{r['reuses']:.0f}"] for r, label in zip(knobs, labels)]))
    rows = [[f"{p['pool']:.0f}", f"{p['stored_samples']:.0f}", fmt(p["estimates"]["rmse"]),
             f"{fmt(p['estimates']['bias'])} ± {fmt(p['estimates']['bias_error'])}",
             f"{p['reuses']:.0f}"] for p in acc["pool_wrap"]]
    out.append(f"\n**Pool wrap**: engine_mixture, L = 8, {s['wrap_runs']:.0f} consecutive "
               f"estimates of {s['wrap_samples']:.0f} samples from one stream\n\n")
    out.append(table(["candidates per lobe", "stored samples", "rel. RMSE", "bias", "reuses"], rows))
    by = {}
    for a in acc["acceptance"]:
        by.setdefault((a["lobe"], a["axis"]), {})[a["degree"]] = a["acceptance"]
    degrees = sorted({a["degree"] for a in acc["acceptance"]})
    rows = [[f"{lobe}, {axis}"] + [f"{100 * v.get(L, float('nan')):.1f}%" for L in degrees]
            for (lobe, axis), v in sorted(by.items())]
    out.append("\n**Exact mode's acceptance Z+/W** (heat lobe: kappa = 2.5 L; kernel: "
               "`KernelLobe`)\n\n")
    out.append(table(["lobe, axis"] + [f"L = {L}" for L in degrees], rows))
    rows = [[m_["degree"], f"{m_['pool']:.0f}", m_["lobes"], f"{m_['samples']:.0f}",
             f"{m_['bytes'] / 2**20:.2f} MiB", f"{m_['bytes'] / m_['samples']:.3f}"]
            for m_ in acc["memory"]]
    out.append("\n**Memory of a baked set** (sphere; bytes per stored sample include headers, "
               "checkpoints and escapes)\n\n")
    out.append(table(["L", "candidates per lobe", "lobes", "stored samples", "resident",
                      "bytes/sample"], rows))
    return "".join(out)


def knob_label(r):
    """What a row varies, short: 'pool 1024', 'resolution 16', 'double', ..."""
    knob = r["knob"]
    if knob == "pool":
        return f"pool {r['pool']:.0f}"
    if knob == "resolution":
        return f"resolution {r['resolution']:.0f}"
    if knob == "depth":
        return f"depth {r['depth']:.0f}"
    if knob == "rings":
        return f"R = {r['tent_rings']:.0f}"
    if knob == "precision":
        return r["precision"]
    if knob == "prune":
        return f"prune {r['prune']:g}"
    if knob == "generator":
        return r["generator"]
    return ""


def plots(m, acc, out_dir):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("trade_report: matplotlib not found (apt-get install python3-matplotlib); "
              "tables only", file=sys.stderr)
        return []
    written = []

    def save(fig, name):
        path = os.path.join(out_dir, name)
        fig.tight_layout()
        fig.savefig(path, dpi=110)
        plt.close(fig)
        written.append(name)

    degrees = sorted({int(n.split("/")[2]) for n in m if n.startswith("BM_Throughput/")})
    if degrees:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for method in METHODS:
            ys = [m.get(f"BM_Throughput/{method}/{L}/pdf") for L in degrees]
            ax.plot(degrees, ys, label=method, **style(method))
        ax.set(xscale="log", yscale="log", xlabel="degree L", ylabel="samples/s (with pdf)",
               title="Steady-state throughput, one thread")
        ax.set_xticks(degrees, [str(L) for L in degrees])
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, "speed_vs_degree.png")
    fresh = sorted({(int(n.split("/")[2]), int(n.split("/")[3]))
                    for n in m if n.startswith("BM_FreshVector/")})
    if fresh:
        L = 8 if any(l2 == 8 for l2, _ in fresh) else fresh[0][0]
        counts = sorted({s for l2, s in fresh if l2 == L})
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for method in METHODS:
            ys = [s / m[f"BM_FreshVector/{method}/{L}/{s}"] * 1e6
                  if m.get(f"BM_FreshVector/{method}/{L}/{s}") else None for s in counts]
            ax.plot(counts, ys, label=method, **style(method))
        ax.set(xscale="log", yscale="log", xlabel="samples per vector S",
               ylabel="microseconds per vector", title=f"Cost of a fresh vector, L = {L}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, "fresh_vector.png")
    rows = [r for r in acc["rows"] if r["density"] == "lobe" and r["degree"] == 8
            and "equal_count" in r and r["method"] != "naive"]
    if rows:
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
        for ax, key, what in ((axes[0], "equal_count",
                               f"{acc['settings']['run_samples']:.0f} samples per estimate"),
                              (axes[1], "equal_time",
                               f"{acc['settings']['run_seconds'] * 1e6:.0f} us per estimate")):
            for method in METHODS:
                mine = [r for r in rows if r["method"] == method]
                if not mine:
                    continue
                ax.scatter([r["rate"] for r in mine], [r[key]["rmse"] for r in mine],
                           label=method, color=style(method)["color"])
                for r in mine:
                    ax.annotate(knob_label(r), (r["rate"], r[key]["rmse"]), fontsize=6,
                                alpha=0.7)
            ax.set(xscale="log", yscale="log", xlabel="samples/s (with pdf, one thread)",
                   title=f"relative RMSE, {what}")
            ax.grid(True, which="both", alpha=0.3)
        axes[0].set_ylabel("relative RMSE of the irradiance estimate")
        axes[0].legend(fontsize=8)
        fig.suptitle("Speed against accuracy, L = 8, sharp oblique lobe, every knob")
        save(fig, "speed_vs_accuracy.png")
    if acc["acceptance"]:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        by = {}
        for a in acc["acceptance"]:
            by.setdefault((a["lobe"], a["axis"]), []).append((a["degree"], a["acceptance"]))
        for (lobe, axis), points in sorted(by.items()):
            points.sort()
            ax.plot([p[0] for p in points], [100 * p[1] for p in points], marker="o",
                    label=f"{lobe}, {axis}")
        ax.set(xscale="log", yscale="log", xlabel="degree L", ylabel="acceptance Z+/W (%)",
               title="Exact mode's acceptance against degree")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, "acceptance.png")
    return written


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("bench", help="trade_bench's --benchmark_out JSON")
    parser.add_argument("accuracy", help="trade_accuracy's JSON")
    parser.add_argument("--out", default=".", help="directory for trade.md and the plots")
    args = parser.parse_args()
    context, m = medians(args.bench)
    with open(args.accuracy) as f:
        acc = json.load(f)
    os.makedirs(args.out, exist_ok=True)
    machine = acc["machine"]
    text = [f"Measured {machine['date']} on {machine['cpu']}, {machine['threads']} hardware "
            f"threads, SIMD target {machine['simd']}; Google Benchmark context: "
            f"{context.get('num_cpus', '?')} CPUs at {context.get('mhz_per_cpu', '?')} MHz.\n"]
    text.append(speed_section(m))
    text.append(accuracy_section(acc))
    images = plots(m, acc, args.out)
    if images:
        text.append("\n" + "\n".join(f"![{i[:-4]}]({i})" for i in images) + "\n")
    path = os.path.join(args.out, "trade.md")
    with open(path + ".tmp", "w") as f:
        f.write("".join(text))
    os.replace(path + ".tmp", path)
    print(f"wrote {path}" + (f" and {len(images)} plots" if images else ""))


if __name__ == "__main__":
    main()
