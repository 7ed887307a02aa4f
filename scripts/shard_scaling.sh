#!/usr/bin/env bash
# Localizer shards at a fixed total load: bench_scale with 1, 2 and 3 shards (1000 tags x 10 Hz x 64
# anchors, 60 s each, one after the other), then a table and a plot of each shard's CPU per fix
# against the shard count: docs/performance/shards.md and docs/performance/shards_cpu.png.
#   bash scripts/shard_scaling.sh [BUILD_BIN_DIR]   (default build/bin; SHARD_BENCH_S=60, SHARD_BENCH_REPEAT=1)
# One run of each varies a lot on a shared 2-core machine (one localizer: 16.5-33 µs per fix over
# runs before the NACK suppression of docs/performance.md, 17-23 µs after): SHARD_BENCH_REPEAT=3 runs the three configurations in turn three times, and the table
# gives each run.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN=${1:-build/bin}
SECONDS_EACH=${SHARD_BENCH_S:-60}
REPEAT=${SHARD_BENCH_REPEAT:-1}
OUT=$(mktemp -d /tmp/shard_scaling.XXXXXX)
for rep in $(seq "$REPEAT"); do
  for n in 1 2 3; do
    echo "shard_scaling: run $rep, $n shard(s), ${SECONDS_EACH} s"
    "$BIN/bench_scale" --duration-s "$SECONDS_EACH" --shards "$n" --json "$OUT/s${n}_$rep.json" --plot-dir "" \
      >"$OUT/s${n}_$rep.out" 2>&1 || { tail -20 "$OUT/s${n}_$rep.out"; exit 1; }
  done
done
/usr/bin/python3 scripts/plot_shard_scaling.py "$OUT" docs/performance/shards.md docs/performance/shards_cpu.png
rm -rf "$OUT"
echo "shard_scaling: wrote docs/performance/shards.md and docs/performance/shards_cpu.png"
