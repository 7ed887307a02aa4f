#!/usr/bin/python3
"""Fits the range error model to the real data sets in tests/data/real and plots the residuals.

    scripts/fit_range_model.py [OUT_DIR]     (default docs/real_ranges; writes PNGs, prints a summary)

The model (docs/real_ranges.md): measured(i, j) = |p_i - p_j| + o_i + o_j + e_ij, o the devices'
range offsets (antenna delays), e_ij a per-pair error that averaging a pair's samples does not remove.
With the motion-capture truth known, o is a linear least-squares fit, and what is left of each
pair's median is e. A robust fit (Huber-like reweighting of long residuals, since multipath only
lengthens ranges) and a MAD give the core spread the calibrator should weight with.
"""
import math
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "data", "real")


def rows(path):
    with open(path) as f:
        return [line.split() for line in f if line.strip() and not line.startswith("#")]


def robust_fit(design, y, iterations=50):
    """Least squares, then long residuals (> 2 core sigma) down-weighted: o and the core sigma."""
    w = np.ones(len(y))
    for _ in range(iterations):
        sw = np.sqrt(w)
        o = np.linalg.lstsq(design * sw[:, None], y * sw, rcond=None)[0]
        e = y - design @ o
        core = 1.4826 * np.median(np.abs(e - np.median(e)))
        w = np.where(e > 2 * core, (2 * core / np.maximum(e, 1e-9)) ** 2, 1.0)
    return o, e, core


def tiers():
    d = os.path.join(ROOT, "tiers_case4_test1")
    truth = {int(r[0]): np.array([float(v) for v in r[1:4]]) for r in rows(os.path.join(d, "truth.txt"))}
    ids = sorted(truth)
    pairs = {}
    for r in rows(os.path.join(d, "samples.txt")):
        a, b = int(r[1]), int(r[2])
        if a < b:
            pairs.setdefault((a, b), []).append(float(r[3]))
    design, y, dist, sd, names = [], [], [], [], []
    for (a, b), v in sorted(pairs.items()):
        true = np.linalg.norm(truth[a] - truth[b])
        row = np.zeros(len(ids))
        row[ids.index(a)] = row[ids.index(b)] = 1.0
        design.append(row)
        y.append(np.median(v) - true)
        dist.append(true)
        sd.append(np.std(v))
        names.append(f"{a}-{b}")
    return ids, np.array(design), np.array(y), np.array(dist), np.array(sd), names


def lias():
    """Per (tag, anchor) pair: the median range error against the truth, its SD and the median
    true distance; the design of per-tag plus per-anchor offsets."""
    d = os.path.join(ROOT, "lias_static_pos4")
    amap = {int(r[0]): np.array([float(v) for v in r[1:4]]) for r in rows(os.path.join(d, "map.txt"))}
    truth = {int(r[0]): np.array([float(v) for v in r[2:5]]) for r in rows(os.path.join(d, "tags_truth.txt"))}
    pairs = {}
    for r in rows(os.path.join(d, "tags.txt")):
        seq, tag, anchor = int(r[0]), int(r[1]), int(r[2])
        true = np.linalg.norm(truth[seq] - amap[anchor])
        pairs.setdefault((tag, anchor), []).append((float(r[3]) - true, true))
    tags = sorted({t for t, _ in pairs})
    anchors = sorted(amap)
    design, y, sd, dist = [], [], [], []
    for (t, a), v in sorted(pairs.items()):
        v = np.array(v)
        row = np.zeros(len(tags) + len(anchors))
        row[tags.index(t)] = row[len(tags) + anchors.index(a)] = 1.0
        design.append(row)
        y.append(np.median(v[:, 0]))
        sd.append(np.std(v[:, 0]))
        dist.append(np.median(v[:, 1]))
    return tags, anchors, np.array(design), np.array(y), np.array(sd), np.array(dist)


def slope_with_se(design, y, x):
    """Least-squares slope of y on x with the offsets of design beside it, and its standard error."""
    a = np.column_stack([design, x])
    coef = np.linalg.lstsq(a, y, rcond=None)[0]
    e = y - a @ coef
    dof = len(y) - np.linalg.matrix_rank(a)
    cov = (e @ e / dof) * np.linalg.pinv(a.T @ a)
    return coef[-1], math.sqrt(cov[-1, -1])


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(ROOT), "..", "..", "docs", "real_ranges")
    os.makedirs(out, exist_ok=True)
    ids, design, y, dist, sd, names = tiers()
    o_ls = np.linalg.lstsq(design, y, rcond=None)[0]
    e_ls = y - design @ o_ls
    o, e, core_t = robust_fit(design, y)
    print("TIERS (7 DW1000 nodes, 21 pairs, anchor-anchor):")
    print(f"  pair error (median - truth): mean {y.mean():+.3f} m, SD {y.std(ddof=1):.3f} m")
    print(f"  per-node offsets (LS): {np.round(o_ls, 3)}  mean {o_ls.mean():+.3f}  SD {o_ls.std(ddof=1):.3f}")
    print(f"  residual after offsets: RMS {math.sqrt(np.mean(e_ls ** 2)):.3f} m; robust core sigma {core_t:.3f} m")
    print(f"  sample SD within a pair: median {np.median(sd):.3f} m")
    k, k_se = slope_with_se(design, y, dist)
    print(f"  residual vs distance (fit with the offsets): slope {k * 100:+.1f} +- {k_se * 100:.1f} cm/m")
    tags, anchors, d2, y2, sd2, dist2 = lias()
    o2_ls = np.linalg.lstsq(d2, y2, rcond=None)[0]
    e2_ls = y2 - d2 @ o2_ls
    _, e2, core_l = robust_fit(d2, y2)
    dof = len(y2) - np.linalg.matrix_rank(d2)
    print("LIAS (8 anchors x 3 tags, 24 pairs, anchor-tag):")
    print(f"  pair error: mean {y2.mean():+.3f} m, SD {y2.std(ddof=1):.3f} m")
    print(f"  residual after per-tag + per-anchor offsets: RMS {math.sqrt(np.sum(e2_ls ** 2) / dof):.3f} m "
          f"(dof-corrected); robust core sigma {core_l:.3f} m")
    a_off = o2_ls[len(tags):] - o2_ls[len(tags):].mean()
    print(f"  anchor offsets about their mean: SD {a_off.std(ddof=1):.3f} m; sample SD within a pair: median {np.median(sd2):.3f} m")
    # Per-tag offsets only beside the slope: per-anchor ones would absorb it (the tags stand
    # together, so each anchor is seen at about one distance).
    k2, k2_se = slope_with_se(d2[:, :len(tags)], y2, dist2)
    print(f"  residual vs distance (per-tag offsets beside it): slope {k2 * 100:+.1f} +- {k2_se * 100:.1f} cm/m")
    print(f"pooled core systematic sigma: {math.sqrt((core_t ** 2 + core_l ** 2) / 2):.3f} m; "
          f"offset spread: {math.sqrt((o_ls.std(ddof=1) ** 2 + a_off.std(ddof=1) ** 2) / 2):.3f} m")

    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].scatter(dist, y, label="median - truth", color="tab:gray")
    ax[0].scatter(dist, e_ls, label="after per-node offsets", color="tab:blue")
    for xv, yv, n in zip(dist, e_ls, names):
        ax[0].annotate(n, (xv, yv), fontsize=6)
    ax[0].axhline(0, color="k", lw=0.5)
    ax[0].set_xlabel("true distance (m)")
    ax[0].set_ylabel("range error (m)")
    ax[0].set_title("TIERS anchor-anchor pairs")
    ax[0].legend(fontsize=8)
    ax[1].bar([str(i) for i in ids], o_ls, color="tab:orange")
    ax[1].set_xlabel("node")
    ax[1].set_ylabel("range offset (m)")
    ax[1].set_title("TIERS per-node offsets (fit with the truth)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "tiers_residuals.png"), dpi=110)
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    ax[0].hist(y2, bins=12, alpha=0.6, label="median - truth")
    ax[0].hist(e2_ls, bins=12, alpha=0.6, label="after per-tag + per-anchor offsets")
    ax[0].set_xlabel("range error (m)")
    ax[0].set_title("LIAS anchor-tag pairs")
    ax[0].legend(fontsize=8)
    ax[1].bar([f"A{a}" for a in anchors], a_off, color="tab:orange")
    ax[1].set_ylabel("anchor offset about the mean (m)")
    ax[1].set_title("LIAS per-anchor offsets")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "lias_residuals.png"), dpi=110)


if __name__ == "__main__":
    main()
