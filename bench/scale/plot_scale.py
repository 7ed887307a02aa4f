#!/usr/bin/env python3
"""Resident memory and CPU per process over a bench_scale run.

Usage: /usr/bin/python3 bench/scale/plot_scale.py SERIES_CSV OUT_PNG [TITLE]

SERIES_CSV is what bench_scale writes: t_s, in_window, then rss_mib:<process> and
cpu_percent:<process> columns. The measurement window is shaded. Exit 3 without matplotlib,
2 on an unreadable CSV.
"""
import csv
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_scale.py: matplotlib is not installed (apt-get install python3-matplotlib)", file=sys.stderr)
    sys.exit(3)


def read(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        print(f"plot_scale.py: {path}: {e}", file=sys.stderr)
        sys.exit(2)
    if not rows or "t_s" not in rows[0]:
        print(f"plot_scale.py: {path}: no samples", file=sys.stderr)
        sys.exit(2)
    return rows


def series(rows, column):
    t, v = [], []
    for r in rows:
        if r.get(column, "") != "":
            t.append(float(r["t_s"]))
            v.append(float(r[column]))
    return t, v


def main():
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    rows = read(sys.argv[1])
    title = sys.argv[3] if len(sys.argv) > 3 else "bench_scale"
    names = [c.split(":", 1)[1] for c in rows[0].keys() if c.startswith("rss_mib:")]
    window = [float(r["t_s"]) for r in rows if r["in_window"] == "1"]

    fig, (ax_rss, ax_cpu) = plt.subplots(2, 1, figsize=(11, 8), sharex=True)
    colors = iter(["tab:blue", "tab:red", "tab:green", "tab:purple", "tab:orange", "tab:brown", "tab:pink"])
    bridges = [n for n in names if n.startswith("uwb_bridge")]
    for name in names:
        if name.startswith("uwb_bridge"):
            # One thin grey line per bridge process; one legend entry for all of them.
            style, color, width = "--", "0.45", 0.8
            label = f"uwb_bridge (each of {len(bridges)})" if name == bridges[0] else None
        else:
            style, color, width, label = "-", next(colors, "black"), 2.0, name
        t, v = series(rows, "rss_mib:" + name)
        ax_rss.plot(t, v, style, color=color, linewidth=width, label=label)
        t, v = series(rows, "cpu_percent:" + name)
        ax_cpu.plot(t, v, style, color=color, linewidth=width, label=label)
    for ax in (ax_rss, ax_cpu):
        if window:
            ax.axvspan(min(window), max(window), color="0.92", zorder=0, label=None)
        ax.grid(True, alpha=0.3)
    ax_rss.set_ylabel("resident memory (VmRSS), MiB")
    ax_cpu.set_ylabel("CPU, % of one core (per second)")
    ax_cpu.set_xlabel("time since launch, s (shaded: measurement window)")
    ax_rss.set_title(title)
    ax_rss.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
