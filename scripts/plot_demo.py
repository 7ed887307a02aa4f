#!/usr/bin/env python3
"""Plots of the uwb_launch demo report, like Figures 4 and 5 of the TIERS 2020 paper.

Usage: /usr/bin/python3 scripts/plot_demo.py REPORT_DIR

Reads the CSV files uwb_launch --report writes (anchor_maps.csv, anchor_drift.csv, tag_fixes.csv,
truth.csv, calibrations.csv) and writes into the same folder:
  error_distributions.png  histograms and boxplots of anchor and tag errors
  errors_over_time.png     anchor (map in use vs truth) and tag errors over time, calibrations marked
  paths.png                paths of anchors and tags, truth vs estimate (world frame)
Exit 3 when matplotlib is missing, 2 on missing or unreadable CSV files.
"""
import csv
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_demo.py: matplotlib is not installed (apt-get install python3-matplotlib)", file=sys.stderr)
    sys.exit(3)


def read(folder, name):
    path = os.path.join(folder, name)
    try:
        with open(path, newline="") as f:
            return list(csv.DictReader(f))
    except OSError as e:
        print(f"plot_demo.py: cannot read {path}: {e}", file=sys.stderr)
        sys.exit(2)


def num(rows, key):
    return [float(r[key]) for r in rows]


def group(rows, key):
    out = {}
    for r in rows:
        out.setdefault(r[key], []).append(r)
    return out


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder = sys.argv[1]
    maps = read(folder, "anchor_maps.csv")
    drift = read(folder, "anchor_drift.csv")
    fixes = read(folder, "tag_fixes.csv")
    truth = read(folder, "truth.csv")
    calibrations = read(folder, "calibrations.csv")
    summary = {r["metric"]: r["value"] for r in read(folder, "summary.csv")}
    dims = "horizontal" if summary.get("anchor_dimensions") == "2" else "3-D"

    times = num(truth, "time") + num(fixes, "time")
    t0 = min(times) if times else 0.0
    cal_times = [float(r["map_time"]) - t0 for r in calibrations]

    # Figure 1: error distributions.
    anchor_err = [float(r["error"]) for r in maps if r["counted"] == "1"]
    tag_err = num(fixes, "error")
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    if anchor_err:
        ax[0].hist(anchor_err, bins=20, color="tab:blue", alpha=0.8, label=f"anchors (n={len(anchor_err)})")
    if tag_err:
        ax[0].hist(tag_err, bins=30, color="tab:orange", alpha=0.6, label=f"tags (n={len(tag_err)})")
    ax[0].set_xlabel(f"{dims} error (m)")
    ax[0].set_ylabel("count")
    ax[0].set_title("Error distribution after each calibration")
    ax[0].legend()
    by_anchor = group([r for r in maps if r["counted"] == "1"], "anchor")
    if by_anchor:
        keys = sorted(by_anchor, key=int)
        ax[1].boxplot([num(by_anchor[k], "error") for k in keys])
        ax[1].set_xticks(range(1, len(keys) + 1), [f"anchor {k}" for k in keys])
    ax[1].set_ylabel(f"{dims} error (m)")
    ax[1].set_title("Anchor error per anchor (map vs truth at its round)")
    by_tag = group(fixes, "tag")
    if by_tag:
        keys = sorted(by_tag, key=int)
        ax[2].boxplot([num(by_tag[k], "error") for k in keys], showfliers=True)
        ax[2].set_xticks(range(1, len(keys) + 1), [f"tag {int(k):04x}" for k in keys])
    ax[2].set_ylabel(f"{dims} error (m)")
    ax[2].set_title("Tag fix error per tag")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "error_distributions.png"), dpi=110)
    plt.close(fig)

    # Figure 2: errors over time with the calibration instants.
    fig, ax = plt.subplots(2, 1, figsize=(12, 7), sharex=True)
    for anchor, rows in sorted(group(drift, "anchor").items(), key=lambda kv: int(kv[0])):
        ax[0].plot([float(r["time"]) - t0 for r in rows], num(rows, "error"), marker=".", label=f"anchor {anchor}")
    ax[0].set_ylabel(f"{dims} error (m)")
    ax[0].set_title("Anchor error of the map in use over time (drift between calibrations)")
    for tag, rows in sorted(by_tag.items(), key=lambda kv: int(kv[0])):
        ax[1].plot([float(r["time"]) - t0 for r in rows], num(rows, "error"), ".", markersize=3, label=f"tag {int(tag):04x}")
    ax[1].set_ylabel(f"{dims} error (m)")
    ax[1].set_xlabel("time since start (s)")
    ax[1].set_title("Tag fix error over time")
    for a in ax:
        for i, t in enumerate(cal_times):
            a.axvline(t, color="grey", linestyle="--", linewidth=0.8, label="calibration (map received)" if i == 0 else None)
        a.grid(alpha=0.3)
        a.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "errors_over_time.png"), dpi=110)
    plt.close(fig)

    # Figure 3: paths, truth vs estimate, world frame.
    fig, ax = plt.subplots(1, 2, figsize=(14, 6))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    tgroups = group(truth, "kind")
    for i, (anchor, rows) in enumerate(sorted(group(tgroups.get("anchor", []), "id").items(), key=lambda kv: int(kv[0]))):
        c = colors[i % len(colors)]
        ax[0].plot(num(rows, "x"), num(rows, "y"), "-", color=c, label=f"anchor {anchor} truth")
        est = [r for r in maps if r["anchor"] == anchor]
        if est:
            ax[0].plot(num(est, "world_x"), num(est, "world_y"), "x", color=c, markersize=8, label=f"anchor {anchor} calibrated")
    ax[0].set_title("Anchor paths (world frame): truth and each calibration")
    for i, (tag, rows) in enumerate(sorted(group(tgroups.get("tag", []), "id").items(), key=lambda kv: int(kv[0]))):
        c = colors[i % len(colors)]
        ax[1].plot(num(rows, "x"), num(rows, "y"), "-", color=c, linewidth=2, label=f"tag {int(tag):04x} truth")
        est = by_tag.get(tag, [])
        if est:
            ax[1].plot(num(est, "world_x"), num(est, "world_y"), ".", color=c, markersize=2, alpha=0.6,
                       label=f"tag {int(tag):04x} fixes")
    ax[1].set_title("Tag paths (world frame): truth and fixes")
    for a in ax:
        a.set_xlabel("x (m)")
        a.set_ylabel("y (m)")
        a.set_aspect("equal", adjustable="datalim")
        a.grid(alpha=0.3)
        a.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "paths.png"), dpi=110)
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
