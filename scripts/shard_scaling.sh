#!/usr/bin/env bash
# Localizer shards at a fixed total load: bench_scale with 1, 2 and 3 shards (1000 tags x 10 Hz x 64
# anchors, 60 s each, one after the other), then a table and a plot of each shard's CPU per fix
# against the shard count: docs/performance/shards.md and docs/performance/shards_cpu.png.
#   bash scripts/shard_scaling.sh [BUILD_BIN_DIR]   (default build/bin; SHARD_BENCH_S=60)
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/bin}
SECONDS_EACH=${SHARD_BENCH_S:-60}
OUT=$(mktemp -d /tmp/shard_scaling.XXXXXX)
for n in 1 2 3; do
  echo "shard_scaling: $n shard(s), ${SECONDS_EACH} s"
  "$BIN/bench_scale" --duration-s "$SECONDS_EACH" --shards "$n" --json "$OUT/s$n.json" --plot-dir "" >"$OUT/s$n.out" 2>&1 ||
    { tail -20 "$OUT/s$n.out"; exit 1; }
done
/usr/bin/python3 scripts/plot_shard_scaling.py "$OUT" docs/performance/shards.md docs/performance/shards_cpu.png
rm -rf "$OUT"
echo "shard_scaling: wrote docs/performance/shards.md and docs/performance/shards_cpu.png"
