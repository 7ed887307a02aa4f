"""Table and plot of bench_scale runs with 1..N localizer shards (scripts/shard_scaling.sh).

  plot_shard_scaling.py DIR OUT.md OUT.png   (DIR holds s1.json, s2.json, ...)
"""
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src, md, png = sys.argv[1:4]
runs = []
for f in sorted(glob.glob(os.path.join(src, "s*.json")), key=lambda p: int(os.path.basename(p)[1:-5])):
    j = json.load(open(f))
    shards = [p for p in j["processes"] if p["name"].startswith("uwb_localizer")]
    runs.append((j, shards))
single = next((1e6 * s[0]["cpu_s"] / s[0]["fixes"] for j, s in runs if j["shards"] == 1), None)

lines = ["| shards | delivered / due | fixes missing from stamp gaps | latency p50 / p99 ms | "
         "each shard: CPU % of a core, fixes, CPU per fix | shards' CPU in all | worst shard / one localizer |",
         "|---|---|---|---|---|---|---|"]
for j, shards in runs:
    per_fix = [1e6 * p["cpu_s"] / p["fixes"] for p in shards]
    cells = "; ".join(f"{p['cpu_percent']:.1f} %, {p['fixes']}, {f:.1f} µs" for p, f in zip(shards, per_fix))
    ratio = f"{max(per_fix) / single:.2f}" if single else "-"
    lines.append(f"| {j['shards']} | {j['delivered_ratio']:.4f} | {j['fixes_missing_from_gaps']} | "
                 f"{j['latency_ms']['p50']:.2f} / {j['latency_ms']['p99']:.2f} | {cells} | "
                 f"{sum(p['cpu_percent'] for p in shards):.1f} % | {ratio} |")
first = runs[0][0]
cfg = first["config"]
head = (f"{cfg['anchors']} anchors, {cfg['tags']} tags at {cfg['rate_hz']:g} Hz through {cfg['bridges']} bridges, "
        f"{cfg['duration_s']:g} s per run, {first['machine']['cores']} cores, runs one after the other "
        f"(first started {first['started_utc']} UTC).")
open(md, "w").write(head + "\n\n" + "\n".join(lines) + "\n")

fig, ax = plt.subplots(figsize=(6.4, 3.6))
for j, shards in runs:
    xs = [j["shards"] + (k - (len(shards) - 1) / 2) * 0.18 for k in range(len(shards))]
    ax.bar(xs, [1e6 * p["cpu_s"] / p["fixes"] for p in shards], width=0.16, color="tab:blue")
if single:
    ax.axhline(1.2 * single, color="tab:red", linestyle="--", label="1.2 x one localizer")
    ax.legend(loc="lower right")
ax.set_xticks([j["shards"] for j, _ in runs])
ax.set_xlabel("localizer shards (fixed total load)")
ax.set_ylabel("CPU per fix of each shard, µs")
ax.set_title(f"{cfg['tags']} tags x {cfg['rate_hz']:g} Hz x {cfg['anchors']} anchors, {first['machine']['cores']} cores")
fig.tight_layout()
fig.savefig(png, dpi=110)
