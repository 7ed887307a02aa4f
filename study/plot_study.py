#!/usr/bin/python3
"""Plots of uwb_study's CSV output: plot_study.py DIR (reads DIR/*.csv, writes DIR/*.png)."""
import csv
import math
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

CASES = ["clean", "realistic"]


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series(rows, x, y):
    out = defaultdict(lambda: ([], []))
    for r in rows:
        key = (r["case"], r["method"])
        out[key][0].append(float(r[x]))
        out[key][1].append(float(r[y]))
    return out


def methods_of(rows):
    seen = []
    for r in rows:
        if r["method"] not in seen:
            seen.append(r["method"])
    return seen


def moving_mean(values, window):
    out, acc, n = [], 0.0, 0
    buf = []
    for v in values:
        buf.append(v)
        if not math.isnan(v):
            acc += v
            n += 1
        if len(buf) > window:
            old = buf.pop(0)
            if not math.isnan(old):
                acc -= old
                n -= 1
        out.append(acc / n if n else float("nan"))
    return out


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "docs/results"
    ts = read(f"{d}/timeseries.csv")
    methods = methods_of(ts)

    for quantity, name, ylabel in [("tag_error_m", "tag_error_timeseries.png", "tag error, m (mean over runs and tags)"),
                                   ("anchor_error_m", "anchor_error_timeseries.png", "anchor error, m (mean over runs, non-origin anchors)")]:
        s = series(ts, "time_s", quantity)
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
        for ax, case in zip(axes, CASES):
            for m in methods:
                t, v = s[(case, m)]
                if t:
                    ax.plot(t, moving_mean(v, 20), label=m, lw=1.2)
            ax.set_title(f"{case} (moving mean over 20 steps)")
            ax.set_xlabel("time, s")
            ax.set_yscale("log")
            ax.grid(True, which="both", alpha=0.3)
        axes[0].set_ylabel(ylabel)
        axes[1].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(f"{d}/{name}", dpi=110)
        plt.close(fig)

    q = series(read(f"{d}/tag_error_quantiles.csv"), "tag_error_m", "quantile")
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), sharey=True)
    for ax, case in zip(axes, CASES):
        for m in methods:
            x, y = q[(case, m)]
            if x:
                ax.plot(x, y, label=m, lw=1.2)
        ax.set_title(f"{case}: tag error CDF")
        ax.set_xlabel("tag error, m")
        ax.set_xscale("log")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("fraction of fixes")
    axes[1].legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(f"{d}/tag_error_cdf.png", dpi=110)
    plt.close(fig)

    summary = read(f"{d}/summary.csv")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for case, marker in zip(CASES, ["o", "s"]):
        for r in summary:
            if r["case"] != case:
                continue
            x, y = float(r["calibrations_per_minute"]), float(r["tag_mean_m"])
            ax.scatter([x], [y], marker=marker)
            ax.annotate(f"{case}: {r['method']}", (x, y), fontsize=7, xytext=(4, 2), textcoords="offset points")
    ax.set_xlabel("calibration rounds per minute")
    ax.set_ylabel("mean tag error, m")
    ax.set_yscale("log")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(f"{d}/cost_vs_error.png", dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
