"""Table and plot of bench_scale runs with 1..N localizer shards (scripts/shard_scaling.sh).

  plot_shard_scaling.py DIR OUT.md OUT.png   (DIR holds s<shards>_<run>.json, or s<shards>.json)
"""
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src, md, png = sys.argv[1:4]


def order(path):
    parts = os.path.basename(path)[1:-5].split("_")  # s<shards>[_<run>].json
    return (int(parts[1]) if len(parts) > 1 else 1, int(parts[0]))


runs, rounds = [], []
for f in sorted(glob.glob(os.path.join(src, "s*.json")), key=order):
    j = json.load(open(f))
    shards = [p for p in j["processes"] if p["name"].startswith("uwb_localizer")]
    runs.append((j, shards))
    rounds.append(order(f)[0])
# Each run against the single localizer of its own round (the one before it), when there is one.
singles = [1e6 * s[0]["cpu_s"] / s[0]["fixes"] if j["shards"] == 1 else None for j, s in runs]
for i in range(1, len(singles)):
    if singles[i] is None:
        singles[i] = singles[i - 1]
single = singles[0]

lines = ["| run | shards | delivered / due | fixes missing from stamp gaps | latency p50 / p99 ms | "
         "each shard: CPU % of a core, fixes, CPU per fix | shards' CPU in all | worst shard / one localizer |",
         "|---|---|---|---|---|---|---|---|"]
for (j, shards), own_single, rnd in zip(runs, singles, rounds):
    per_fix = [1e6 * p["cpu_s"] / p["fixes"] for p in shards]
    cells = "; ".join(f"{p['cpu_percent']:.1f} %, {p['fixes']}, {f:.1f} µs" for p, f in zip(shards, per_fix))
    ratio = f"{max(per_fix) / own_single:.2f}" if own_single else "-"
    lines.append(f"| {rnd} | {j['shards']} | {j['delivered_ratio']:.4f} | {j['fixes_missing_from_gaps']} | "
                 f"{j['latency_ms']['p50']:.2f} / {j['latency_ms']['p99']:.2f} | {cells} | "
                 f"{sum(p['cpu_percent'] for p in shards):.1f} % | {ratio} |")
first = runs[0][0]
cfg = first["config"]
head = (f"{cfg['anchors']} anchors, {cfg['tags']} tags at {cfg['rate_hz']:g} Hz through {cfg['bridges']} bridges, "
        f"{cfg['duration_s']:g} s per run, {first['machine']['cores']} cores, runs one after the other "
        f"(first started {first['started_utc']} UTC).")
open(md, "w").write(head + "\n\n" + "\n".join(lines) + "\n")

fig, ax = plt.subplots(figsize=(6.4, 3.6))
n_rounds = max(rounds)
colors = ["tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown"]
for (j, shards), rnd in zip(runs, rounds):
    width = 0.8 / n_rounds / len(shards)
    left = j["shards"] - 0.4 + (rnd - 1) * 0.8 / n_rounds
    xs = [left + (k + 0.5) * width for k in range(len(shards))]
    ax.bar(xs, [1e6 * p["cpu_s"] / p["fixes"] for p in shards], width=0.9 * width,
           color=colors[(rnd - 1) % len(colors)], label=f"run {rnd}" if j["shards"] == 1 else None)
if single and n_rounds == 1:
    ax.axhline(1.2 * single, color="tab:red", linestyle="--", label="1.2 x one localizer")
ax.legend(loc="lower right")
ax.set_xticks([j["shards"] for j, _ in runs])
ax.set_xlabel("localizer shards (fixed total load)")
ax.set_ylabel("CPU per fix of each shard, µs")
ax.set_title(f"{cfg['tags']} tags x {cfg['rate_hz']:g} Hz x {cfg['anchors']} anchors, {first['machine']['cores']} cores")
fig.tight_layout()
fig.savefig(png, dpi=110)
